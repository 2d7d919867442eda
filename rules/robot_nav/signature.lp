% Signature of the robot-navigation domain (the paper's Section 5.2 and Appendix D, Table 3).
% Circles are objects; `start` names the robot's place before it has visited any circle.

% Subgoal (P_G): the robot comes into circle X (its ordering constraint met).
subgoal(achieve_obj, 1).

% Properties (P_C): reachability within the option's step budget, and each circle's colour.
% The paper's four training colours, and green and blue for the second test layout.
property(connect, 2).
property(is_red, 1).
property(is_yellow, 1).
property(is_grey, 1).
property(is_black, 1).
property(is_green, 1).
property(is_blue, 1).

% Events (P_E): some circle of the colour has been visited.
event(visited_red, 0).
event(visited_yellow, 0).
event(visited_grey, 0).
event(visited_black, 0).
event(visited_green, 0).
event(visited_blue, 0).

type(achieve_obj, (obj,)).
type(connect, (obj, obj)).
type(is_red, (obj,)).
type(is_yellow, (obj,)).
type(is_grey, (obj,)).
type(is_black, (obj,)).
type(is_green, (obj,)).
type(is_blue, (obj,)).

max_body(4).
max_vars(3).
