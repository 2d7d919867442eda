% Signature of the room domain (the paper's Section 5.1 and Appendix C, Table 2).
% The language bias for learning and checking rule files: which predicates exist, their roles,
% argument types, and how long a learned rule body may be. Read by grounding these facts with clingo.

% Subgoal (P_G): the robot comes to room X.
subgoal(reach_room, 1).

% Properties (P_C), constant in an episode, known once a room has been seen:
% a corridor without a lock, a lock of colour C between two rooms, the key colour in a room.
property(connect, 2).
property(lock, 3).
property(room_has_key_color, 2).

% Events (P_E): the room was visited in this episode; the robot holds the key of colour C.
event(visited, 1).
event(has_key_color, 1).

% Argument types: variables in learned rules only meet where their types agree.
type(reach_room, (room,)).
type(connect, (room, room)).
type(lock, (room, room, color)).
type(room_has_key_color, (room, color)).
type(visited, (room,)).
type(has_key_color, (color,)).

max_body(4).
max_vars(4).
