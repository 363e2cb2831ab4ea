# svr on Kubernetes: one svr-server per pod, one GPU per pod, behind ingress-nginx.
#   Deployment svr   the CUDA image (docker/Dockerfile.cuda, pushed to your registry as
#                    svr-cuda:latest), `nvidia.com/gpu: 1` (NVIDIA device plugin), probes on
#                    /healthz, datasets from the read-only PVC svr-datasets at /data.
#   Service svr      ClusterIP on port 8080.
#   Ingress svr      ingressClassName nginx; WebSocket streams (/api/v1/stream?session=ID) stick
#                    to a pod by the session id (consistent hash of $arg_session), long read/send
#                    timeouts for the streams, no response buffering.
# Check offline: kubectl apply --dry-run=client --validate=false -f docker/k8s/
# Apply:         kubectl apply -f docker/k8s/   (fill the PVC with datasets first: they are
#                directories from svr-preprocess build, checked with svr-preprocess verify)
# The pods listen on 0.0.0.0:8080 (pod network), unlike the host-network containers of compose.
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: svr-datasets
  labels: {app.kubernetes.io/name: svr}
spec:
  accessModes: [ReadOnlyMany]
  resources:
    requests:
      storage: 50Gi
---
apiVersion: apps/v1
kind: Deployment
metadata:
  name: svr
  labels: {app.kubernetes.io/name: svr}
spec:
  replicas: 2
  selector:
    matchLabels: {app.kubernetes.io/name: svr}
  strategy:
    type: RollingUpdate
    rollingUpdate: {maxUnavailable: 0, maxSurge: 1}
  template:
    metadata:
      labels: {app.kubernetes.io/name: svr}
    spec:
      # Streams get going_away on SIGTERM and reconnect through the Ingress to another pod.
      terminationGracePeriodSeconds: 10
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
      containers:
        - name: svr-server
          image: svr-cuda:latest
          imagePullPolicy: IfNotPresent
          args: ["--backend", "cuda"]
          env:
            - {name: SVR_LISTEN, value: "0.0.0.0:8080"}
            - {name: SVR_DATA, value: /data}
          ports:
            - {name: http, containerPort: 8080, protocol: TCP}
          resources:
            limits:
              nvidia.com/gpu: 1
              memory: 16Gi
            requests:
              cpu: "2"
              memory: 4Gi
          readinessProbe:
            httpGet: {path: /healthz, port: http}
            initialDelaySeconds: 2
            periodSeconds: 5
            failureThreshold: 2
          livenessProbe:
            httpGet: {path: /healthz, port: http}
            initialDelaySeconds: 10
            periodSeconds: 15
            timeoutSeconds: 5
            failureThreshold: 3
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities: {drop: [ALL]}
          volumeMounts:
            - {name: datasets, mountPath: /data, readOnly: true}
            - {name: tmp, mountPath: /tmp}
      volumes:
        - name: datasets
          persistentVolumeClaim: {claimName: svr-datasets, readOnly: true}
          # or, with the datasets copied to every GPU node:
          # hostPath: {path: /srv/svr/datasets, type: Directory}
        - name: tmp
          emptyDir: {}
---
apiVersion: v1
kind: Service
metadata:
  name: svr
  labels: {app.kubernetes.io/name: svr}
spec:
  type: ClusterIP
  selector: {app.kubernetes.io/name: svr}
  ports:
    - {name: http, port: 8080, targetPort: http, protocol: TCP}
---
apiVersion: networking.k8s.io/v1
kind: Ingress
metadata:
  name: svr
  labels: {app.kubernetes.io/name: svr}
  annotations:
    # A session's stream and its reconnections go to the same pod while it lives (consistent
    # hash on ?session=ID); when the pod goes, the client reconnects and lands on another.
    nginx.ingress.kubernetes.io/upstream-hash-by: "$arg_session"
    # WebSocket: ingress-nginx forwards Upgrade/Connection itself; keep idle streams open.
    nginx.ingress.kubernetes.io/proxy-read-timeout: "3600"
    nginx.ingress.kubernetes.io/proxy-send-timeout: "3600"
    nginx.ingress.kubernetes.io/proxy-buffering: "off"
    nginx.ingress.kubernetes.io/proxy-request-buffering: "off"
    nginx.ingress.kubernetes.io/proxy-body-size: "8m"
    nginx.ingress.kubernetes.io/ssl-redirect: "true"
spec:
  ingressClassName: nginx
  tls:
    - hosts: [svr.example.org]
      secretName: svr-tls
  rules:
    - host: svr.example.org
      http:
        paths:
          - path: /
            pathType: Prefix
            backend:
              service:
                name: svr
                port: {name: http}
