# Three svr-server render servers behind nginx, every container on the host's network (traffic
# stays on loopback; never Docker's default bridge). Written for Debian's docker-compose 1.29.
#   svr1..svr3  svr:latest (docker/build-image.sh) on 127.0.0.1:8081, :8082, :8083
#   nginx       svr-nginx:latest (docker/Dockerfile.nginx, built by compose) on 127.0.0.1:8080
#               (http/ws) and 127.0.0.1:8443 (https/wss), sessions sticky by ?session=ID;
#               its config is docker/nginx.conf, its certificate docker/tls/ (docker/make-cert.sh).
# Usage (root; dockerd from docker/start-dockerd.sh):
#   docker/build-image.sh && docker/make-cert.sh
#   docker-compose -f docker/compose.yaml up -d --build     # then http://127.0.0.1:8080/
#   docker-compose -f docker/compose.yaml down
# SVR_BASE (default svr-base:bookworm, from docker/make-base-image.sh) is nginx's base image.
# The servers serve the sample dataset built into svr:latest; to serve host datasets instead,
# add an override file (docker-compose -f docker/compose.yaml -f data.yaml up -d) holding, for
# each of svr1..svr3:   volumes: ["/srv/datasets:/data:ro"]   (datasets are read-only dirs).
version: "2.4"

x-svr: &svr
  image: svr:latest
  network_mode: host
  # appended to svr-server --data /data --web /srv/svr/web --listen $SVR_LISTEN: the rate limit
  # counts the client nginx names in X-Forwarded-For
  command: ["--trusted-proxy", "127.0.0.1"]
  restart: unless-stopped
  stop_grace_period: 5s

services:
  svr1:
    <<: *svr
    environment:
      SVR_LISTEN: 127.0.0.1:8081
  svr2:
    <<: *svr
    environment:
      SVR_LISTEN: 127.0.0.1:8082
  svr3:
    <<: *svr
    environment:
      SVR_LISTEN: 127.0.0.1:8083
  nginx:
    image: svr-nginx:latest
    build:
      context: .
      dockerfile: Dockerfile.nginx
      network: host
      args:
        BASE: ${SVR_BASE:-svr-base:bookworm}
    network_mode: host
    restart: unless-stopped
    volumes:
      - ./nginx.conf:/etc/svr/nginx.conf:ro
      - ./tls:/etc/svr/tls:ro
    depends_on:
      - svr1
      - svr2
      - svr3

