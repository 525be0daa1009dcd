"""Exercise declarations, one module per chapter (``ch00_simulation`` ... ``ch07_harmonic_response``).

Each module defines ``EXERCISES``, a list of :class:`autograder.registry.Exercise`, usually built with
the helpers in :mod:`autograder.exercises.builders`.
"""
