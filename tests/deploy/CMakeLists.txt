# Deployment checks of docker/ (label "deploy"): shell scripts run as they are, each skipping
# (exit 77) with one line where its tool is missing or dockerd cannot start.
#   ctest --test-dir build -L deploy
set(deploy_dir ${CMAKE_CURRENT_SOURCE_DIR})

# The image: docker/build-image.sh, then a host-network container serving /healthz and a render.
# The first build (Debian packages and compile in the image) takes minutes; later ones reuse
# Docker's layer cache. PROCESSORS 2: the image's compile wants both cores.
add_test(NAME docker_image_test COMMAND bash ${deploy_dir}/docker_image_test.sh)
set_tests_properties(docker_image_test PROPERTIES
    SKIP_RETURN_CODE 77 TIMEOUT 1800 PROCESSORS 2 LABELS "deploy;docker")

# docker/k8s/: kubectl apply --dry-run=client against a loopback stand-in for API discovery.
add_test(NAME k8s_manifest_test COMMAND bash ${deploy_dir}/k8s_manifest_test.sh)
set_tests_properties(k8s_manifest_test PROPERTIES
    SKIP_RETURN_CODE 77 TIMEOUT 60 LABELS "deploy;k8s")

# docker/compose.yaml: docker-compose config, host networking only.
add_test(NAME compose_config_test COMMAND bash ${deploy_dir}/compose_config_test.sh)
set_tests_properties(compose_config_test PROPERTIES
    SKIP_RETURN_CODE 77 TIMEOUT 60 LABELS "deploy;compose")

# Three CPU servers behind nginx (docker/run-local.sh): svr-loadtest's 6 sessions and HTTP
# renders through it while one server is killed with kill -9; then the viewer over TLS.
add_test(NAME nginx_scaleout_test COMMAND bash ${deploy_dir}/scaleout_test.sh ${PROJECT_BINARY_DIR}/bin)
set_tests_properties(nginx_scaleout_test PROPERTIES
    SKIP_RETURN_CODE 77 TIMEOUT 180 PROCESSORS 2 LABELS "deploy;nginx")
