"""A corotational shell finite-element solver, with no REBO in it.

It takes plain values: node positions and triangles, a ``linear.Material``, crease
springs as ``creases.CreaseLines`` with a crease law, the supports as held and
driven nodes, and contact as the groups of nodes and faces that may touch.

* ``elements``      flat shell triangles (DKT bending + GT9 membrane), vectorised;
* ``vec3``          3-vectors and 3x3 matrices stored component-first;
* ``creases``       crease laws (``ArcCrease``, ``YieldingCrease``) and crease frames;
* ``linear``        the small-strain system, its factorisation, K and the first bifurcation;
* ``corotational``  geometrically nonlinear element and crease-spring forces, their tangent;
* ``contact``       penalty contact between plies, on the caller's rule of who may touch;
* ``path``          displacement-controlled path following and snaps;
* ``cycles``        load cycles (loading, unloading, reloading) on a path solver;
* ``continuation``  arc-length continuation past limit points and snap-backs;
* ``roof``          the published benchmark it is verified on (Sze's hinged roof; the von Mises
  truss is in tests/test_continuation.py).

Units: mm, N, N mm, rad.  Nothing here imports from the rest of ``rebo_fold`` but
``rebo_fold.errors``.
"""
