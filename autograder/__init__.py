"""dyncourse's autograder: exercise registry, checks, sealed execution and the nbgrader pipeline."""
