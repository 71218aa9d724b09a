"""cfsr: dynamics of controlled-floating space robots (spacecraft base + tree of arms).

A thin numpy API over the Rust ``cfsr-core`` library. Conventions follow Pinocchio's
free-flyer layout; see ``help(cfsr.Robot)``.

>>> import cfsr
>>> robot = cfsr.Robot.default()
>>> q = robot.random_configuration(0)
>>> H = robot.mass_matrix(q)
"""

from ._cfsr import Robot, __version__

__all__ = ["Robot", "__version__"]
