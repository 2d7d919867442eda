% Reference transition rules of the minigrid domain (docs/minigrid.md), in the rule-file contract
% (docs/rule-files.md).
%
% precondition part -- input: the state's properties and events, cur_act(X,Y) (the agent at X,
%   subgoal object Y); derives: reach(Y) when the agent can reach Y.
% effect part -- input: the same facts, the properties observed on arrival, and reach(X) for the
%   object reached; derives: carrying(X) for what the agent picks up, del(carrying(O)) for what it drops.

#program precondition.
% Whatever lies on the agent's way without a locked door can be reached: a door opens, a key is picked up.
reach(Y) :- cur_act(X,Y), connect(X,Y).
% A locked door opens while the agent carries a key of its colour.
reach(Y) :- cur_act(X,Y), lock(X,Y), carrying(K), opens(K,Y).

#program effect.
% Reaching a key, a ball or a box picks it up.
carrying(X) :- reach(X), is_key(X).
carrying(X) :- reach(X), is_ball(X).
carrying(X) :- reach(X), is_box(X).
% The agent carries one object at a time: picking one up drops the one it carried.
del(carrying(O)) :- reach(X), is_key(X), carrying(O).
del(carrying(O)) :- reach(X), is_ball(X), carrying(O).
del(carrying(O)) :- reach(X), is_box(X), carrying(O).
