"""nbgrader configuration of the dyncourse course (this folder is the course root).

The settings themselves live in ``autograder.nbgrader_course.configure`` so that the ``dyncourse``
command, grading runs and a plain ``nbgrader`` call in this folder all agree.
"""

from pathlib import Path

from autograder.nbgrader_course import configure

c = get_config()  # noqa: F821 - provided by nbgrader's config loader
configure(c, Path(__file__).resolve().parent)
