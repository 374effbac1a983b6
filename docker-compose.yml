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

volumes:
  morphspace-data:
