# Sourced by the device batches: workerMetrics PORT prints the per-worker gauges
# (svr_worker_*) of the svr-server listening on 127.0.0.1:PORT, from /metrics over bash's
# /dev/tcp (the GPU machine has no curl).
workerMetrics() {
    exec 3<>/dev/tcp/127.0.0.1/"$1"
    printf 'GET /metrics HTTP/1.0\r\n\r\n' >&3
    grep svr_worker_ <&3 | grep -v "^#"
    exec 3<&-
}
