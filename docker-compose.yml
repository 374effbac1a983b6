# `docker compose up`: one service on its embedded SQLite (the default).
# `docker compose --profile postgres up`: PostgreSQL and two stateless
# replicas of the service on it, at :8081 and :8082; put any HTTP load
# balancer in front of them (see the README's "Scaling out on PostgreSQL").
services:
  morphspace:
    build: .
    ports:
      - "8080:8080"
    environment:
      MORPHSPACE_BIND: 0.0.0.0:8080
      MORPHSPACE_DATABASE: sqlite:///data/morphspace.db
      MORPHSPACE_LOG_FORMAT: json
    volumes:
      - morphspace-data:/data
    stop_signal: SIGTERM
    stop_grace_period: 30s
    restart: unless-stopped

  postgres:
    profiles: ["postgres"]
    image: postgres:16
    environment:
      POSTGRES_USER: morphspace
      POSTGRES_PASSWORD: morphspace
      POSTGRES_DB: morphspace
    volumes:
      - postgres-data:/var/lib/postgresql/data
    healthcheck:
      test: ["CMD-SHELL", "pg_isready -U morphspace -d morphspace"]
      interval: 2s
      timeout: 3s
      retries: 30
    restart: unless-stopped

  replica-a: &replica
    profiles: ["postgres"]
    build: .
    ports:
      - "8081:8080"
    environment: &replica-env
      MORPHSPACE_BIND: 0.0.0.0:8080
      MORPHSPACE_DATABASE: postgres://morphspace:morphspace@postgres:5432/morphspace
      MORPHSPACE_LOG_FORMAT: json
    depends_on:
      postgres:
        condition: service_healthy
    stop_signal: SIGTERM
    stop_grace_period: 30s
    restart: unless-stopped

  replica-b:
    <<: *replica
    ports:
      - "8082:8080"
    environment: *replica-env

volumes:
  morphspace-data:
  postgres-data:
