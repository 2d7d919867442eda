% Reference rules of the synthetic two-held-items domain.
#program precondition.
% A box opens when both the items it needs are held.
open_box(Y) :- cur_act(X,Y), needs_a(Y,Z), holds(Z), needs_b(Y,T), holds(T).

#program effect.
% Every box opened counts as opened.
opened(X) :- open_box(X).
% Opening a box takes the item inside.
holds(Z) :- open_box(X), contains(X,Z).
