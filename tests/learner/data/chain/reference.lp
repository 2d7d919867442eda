% Reference rules of the synthetic chain domain: a five-literal precondition.
#program precondition.
% A linked, tall node is reachable when it is near a lit node.
at(Y) :- cur_act(X,Y), link(X,Y), tall(Y), near(Y,Z), lit(Z).

#program effect.
% Every node reached is seen.
seen(X) :- at(X).
