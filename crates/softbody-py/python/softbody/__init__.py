"""softbody: real-time elastic bodies made of particles, by meshless shape matching.

Bodies are built from 0/1 blueprints, built-in shapes, grids, point sets or pictures. Drag their
particles, release them, and they spring back to their shape (Müller et al. 2005's shape
matching), alone or in a world with gravity, walls, obstacles and collisions. Positions and
velocities are NumPy arrays; scene files run here give what ``softbody simulate`` writes, bit
for bit.

>>> import softbody
>>> body = softbody.Body.builtin("glass", spacing=6.0, origin=(256.0, 256.0))
>>> i = body.pick((322.0, 320.0), radius=12.0)
>>> body.drag(i, (40.0, 20.0))
>>> body.release()
>>> body.step(0.1, 100)
>>> body.positions.shape[1]
2
"""

from ._softbody import Body, BodyResult, Result, Scene, World, __version__, params, render

__all__ = ["Body", "BodyResult", "Result", "Scene", "World", "params", "render", "__version__"]
