% Signature of the tiny_line domain: cells on a line, a gate that opens with the ticket.
% subgoal: the robot comes to cell X.
subgoal(at, 1).
% properties: a free passage between neighbouring cells; a gate between them; where the ticket lies.
property(path, 2).
property(gate, 2).
property(ticket_in, 1).
% event: the robot holds the ticket.
event(has_ticket, 0).

type(at, (cell,)).
type(path, (cell, cell)).
type(gate, (cell, cell)).
type(ticket_in, (cell,)).

max_body(3).
max_vars(3).
