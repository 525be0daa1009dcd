# The instructors' image: everything -- the student runtime, the instructor side (reference answers,
# grader, `dyncourse`), nbgrader with formgrader and create-assignment.  Never give it to a student.
FROM python:3.11-slim
RUN useradd --create-home --uid 1000 jovyan
COPY runtime /opt/dyncourse/runtime
COPY pyproject.toml README.md /opt/dyncourse/
COPY autograder /opt/dyncourse/autograder
COPY course /opt/dyncourse/course
COPY assignments/source /home/jovyan/course/source
COPY assignments/nbgrader_config.py /home/jovyan/course/nbgrader_config.py
RUN pip install --no-cache-dir /opt/dyncourse/runtime '/opt/dyncourse[hub,dask]' \
 && chown -R jovyan /home/jovyan/course
COPY deploy/jupyter/instructors /etc/jupyter
ENV DYNCOURSE_COURSE=/home/jovyan/course
USER jovyan
WORKDIR /home/jovyan
CMD ["jupyterhub-singleuser"]
