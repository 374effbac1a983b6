# Build the morphspace binary, then run it on a slim image with the database
# on a volume.
FROM rust:1-slim-bookworm AS build
WORKDIR /src
COPY . .
RUN cargo build --release -p morphspace-server --locked

FROM debian:bookworm-slim
RUN useradd --system --home /data morphspace && mkdir -p /data && chown morphspace /data
COPY --from=build /src/target/release/morphspace /usr/local/bin/morphspace
USER morphspace
WORKDIR /data
ENV MORPHSPACE_BIND=0.0.0.0:8080 \
    MORPHSPACE_DATABASE=sqlite:///data/morphspace.db
EXPOSE 8080
VOLUME ["/data"]
ENTRYPOINT ["morphspace"]
CMD ["serve"]
