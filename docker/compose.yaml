# docker compose -f docker/compose.yaml up --build
# The DB persists in the named volume; put bearer tokens (one per line) in docker/tokens.txt.
services:
  mpbench:
    build:
      context: ..
      dockerfile: docker/Dockerfile
    ports:
      - "127.0.0.1:8080:8080"
    volumes:
      - mpbench-data:/data
      - ./tokens.txt:/run/secrets/mpbench-tokens:ro
    command: ["--token-file", "/run/secrets/mpbench-tokens"]
    restart: unless-stopped
    stop_signal: SIGTERM
    stop_grace_period: 60s
volumes:
  mpbench-data:
