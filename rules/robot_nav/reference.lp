% Reference transition rules of the robot-navigation domain, in the hilp rule-file contract
% (docs/rule-files.md): the paper's rules of Section 5.2, plus unconstrained rules for the colours
% of the second test layout (green, blue).
%
% precondition part -- input: colours, connect/2, visited_* events, cur_act(X,Y) (robot at X,
%   subgoal circle Y); derives: achieve_obj(Y) when circle Y can be visited.
% effect part -- input: the same facts plus achieve_obj(X) for the circle reached;
%   derives: the visited_* event of X's colour.

#program precondition.
% Red, grey and the test colours can be visited whenever the circle is in reach.
achieve_obj(Y) :- cur_act(X,Y), connect(X,Y), is_red(Y).
achieve_obj(Y) :- cur_act(X,Y), connect(X,Y), is_grey(Y).
achieve_obj(Y) :- cur_act(X,Y), connect(X,Y), is_green(Y).
achieve_obj(Y) :- cur_act(X,Y), connect(X,Y), is_blue(Y).
% A yellow circle counts only after a red one, a black one only after a grey one.
achieve_obj(Y) :- cur_act(X,Y), connect(X,Y), is_yellow(Y), visited_red.
achieve_obj(Y) :- cur_act(X,Y), connect(X,Y), is_black(Y), visited_grey.

#program effect.
% Reaching a circle marks its colour as visited.
visited_red :- achieve_obj(X), is_red(X).
visited_yellow :- achieve_obj(X), is_yellow(X).
visited_grey :- achieve_obj(X), is_grey(X).
visited_black :- achieve_obj(X), is_black(X).
visited_green :- achieve_obj(X), is_green(X).
visited_blue :- achieve_obj(X), is_blue(X).
