% Signature of a synthetic domain whose precondition needs a body of five literals.
subgoal(at, 1).
property(link, 2).
property(tall, 1).
property(near, 2).
property(lit, 1).
event(seen, 1).
type(at, (node,)).
type(link, (node, node)).
type(tall, (node,)).
type(near, (node, node)).
type(lit, (node,)).
type(seen, (node,)).
max_body(5).
max_vars(3).
