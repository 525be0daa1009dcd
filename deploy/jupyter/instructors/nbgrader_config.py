# written by `dyncourse hub start`: the course and the exchange every instructor's nbgrader uses.
c = get_config()  # noqa: F821
c.CourseDirectory.course_id = 'dyncourse'
c.Exchange.root = '/srv/nbgrader/exchange'
