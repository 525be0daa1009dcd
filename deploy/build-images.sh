#!/usr/bin/env bash
# Build the two images values.yaml names, from the repository root: the students' (the student runtime
# alone) and the instructors' (everything, formgrader and the sealed grader).  Push them where the
# cluster pulls from, e.g. REGISTRY=registry.example.edu/ deploy/build-images.sh --push
set -eu
cd "$(dirname "$0")/.."
REGISTRY=${REGISTRY:-}
TAG=0.2.0
docker build -f deploy/student.Dockerfile -t "${REGISTRY}dyncourse-student:${TAG}" .
docker build -f deploy/instructor.Dockerfile -t "${REGISTRY}dyncourse-instructor:${TAG}" .
if [ "${1:-}" = --push ]; then
  docker push "${REGISTRY}dyncourse-student:${TAG}"
  docker push "${REGISTRY}dyncourse-instructor:${TAG}"
fi
