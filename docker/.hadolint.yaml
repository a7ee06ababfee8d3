# hadolint's settings for docker/Dockerfile (tests/python/test_docker.py runs it).
ignored:
  # Debian's package versions move within a point release (security updates), so pinned
  # versions stop installing; the base image's point release is what is pinned.
  - DL3008
