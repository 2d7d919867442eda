% Signature of a synthetic domain whose precondition asks for two things held at once: one event
% predicate used twice in a body, with different variables (issue 13's "two-held-items shape").
subgoal(open_box, 1).
property(needs_a, 2).
property(needs_b, 2).
property(contains, 2).
event(holds, 1).
event(opened, 1).
type(open_box, (box,)).
type(needs_a, (box, item)).
type(needs_b, (box, item)).
type(contains, (box, item)).
type(holds, (item,)).
type(opened, (box,)).
max_body(5).
max_vars(4).
