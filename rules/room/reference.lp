% Reference transition rules of the room domain, in the hilp rule-file contract (docs/rule-files.md).
% The paper's learned rules (Section 5.1) plus the delete rule for holding one key at a time.
%
% precondition part -- input: the state's properties and events, cur_act(X,Y) (robot in room X,
%   subgoal room Y); derives: reach_room(Y) when the subgoal can be achieved.
% effect part -- input: the state's properties and events, what is observed in the new room,
%   reach_room(X) for the room reached; derives: new event atoms and del(E) for events that end.

#program precondition.
% An open corridor leads straight to the next room.
reach_room(Y) :- cur_act(X,Y), connect(X,Y).
% A lock lets the robot through while it holds the key of the lock's colour.
reach_room(Y) :- cur_act(X,Y), lock(X,Y,C), has_key_color(C).

#program effect.
% Every room reached counts as visited.
visited(X) :- reach_room(X).
% Entering a room that holds a key picks the key up.
has_key_color(C) :- reach_room(X), room_has_key_color(X,C).
% The robot holds one key at a time: picking up a key drops the one held.
del(has_key_color(D)) :- reach_room(X), room_has_key_color(X,C), has_key_color(D), D != C.
