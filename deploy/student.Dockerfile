# The students' image: the student runtime, JupyterLab and nbgrader's student tools, and nothing of the
# instructor side (no course/, no autograder/: no reference answers, no grader).
FROM python:3.11-slim
RUN useradd --create-home --uid 1000 jovyan
COPY runtime /tmp/runtime
RUN pip install --no-cache-dir '/tmp/runtime[lab,hub]' 'jupyterhub==6.1.1' \
 && rm -rf /tmp/runtime
# Students: formgrader and create-assignment off, Assignments list and Validate on (as on the one-server hub).
COPY deploy/jupyter/students /etc/jupyter
USER jovyan
WORKDIR /home/jovyan
CMD ["jupyterhub-singleuser"]
