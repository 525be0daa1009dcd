"""dyncourse's answer key: the verified reference implementation of every graded function.

One module per model (``pendulum``, ``double_pendulum``, ``coordinates``, ``bowl``, ``rotations``,
``euler_rates``, ``projectile``, ``momentum``, ``rotating_frames``, ``hoop``, ``rigid_body``,
``heavy_top``, ``laplace``, ``vibration``), each with its parameters and an ASCII sketch.  It belongs
to the instructor side (the ``dyncourse-instructor`` distribution) and never reaches a student's
machine: the tools the notebooks use (``simulate``, ``Event``, ``Model``, plotting) are the student
runtime's (:mod:`dyncourse`), and the sealed grader hides this package from graded code.
"""
