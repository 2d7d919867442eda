% Reference rules of the tiny_line domain (docs/domains.md), in the rule-file contract.
% precondition -- input: path/2, gate/2, ticket_in/1, has_ticket, cur_act(X,Y); derives at(Y).
% effect -- input: the same and at(X) for the cell reached; derives has_ticket.

#program precondition.
% A free passage leads to the neighbouring cell.
at(Y) :- cur_act(X,Y), path(X,Y).
% A gate lets the robot through while it holds the ticket.
at(Y) :- cur_act(X,Y), gate(X,Y), has_ticket.

#program effect.
% Entering the cell where the ticket lies picks it up.
has_ticket :- at(X), ticket_in(X).
