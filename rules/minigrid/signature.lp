% Signature of the minigrid domain (docs/minigrid.md): Farama's MiniGrid envs, labelled from what
% the agent has seen so far. Objects are named by type and colour (key_yellow, door_red_2, goal);
% `start` names the agent's place before it has reached anything. Read by grounding these facts.

% Subgoal (P_G): the agent reaches object X -- stands on the goal square, stands in door X (opening
% it first), or picks up key, ball or box X (dropping what it carries beside it first) -- or seen
% room X (room1, ...): stands on one of its cells, then looks around once.
subgoal(reach, 1).

% Properties (P_C), as observed now:
% Y can be reached from where reaching X leaves the agent, over seen walkable cells, without a key;
% ... and Y is a locked door so reached; key K is the colour of locked door D.
property(connect, 2).
property(lock, 2).
property(opens, 2).
% what each seen object is, its colour, the rooms it is in (a door is in the rooms on both sides),
% and the state of each seen door.
property(is_key, 1).
property(is_ball, 1).
property(is_box, 1).
property(is_door, 1).
property(is_goal, 1).
property(color, 2).
property(in_room, 2).
property(open, 1).
property(closed, 1).
property(locked, 1).
% every cell of seen room R has been seen (a room is a subgoal only while it is not).
property(explored, 1).

% Event (P_E): the agent carries object X (one at a time).
event(carrying, 1).

type(reach, (obj,)).
type(connect, (obj, obj)).
type(lock, (obj, obj)).
type(opens, (obj, obj)).
type(is_key, (obj,)).
type(is_ball, (obj,)).
type(is_box, (obj,)).
type(is_door, (obj,)).
type(is_goal, (obj,)).
type(color, (obj, color)).
type(in_room, (obj, room)).
type(open, (obj,)).
type(closed, (obj,)).
type(locked, (obj,)).
type(explored, (obj,)).
type(carrying, (obj,)).

max_body(4).
max_vars(3).
