# formgrader as a hub service on Kubernetes: the instructor image, as the grader, on the grading volume.
# kubectl apply -f deploy/formgrader.yaml  (with a Secret `dyncourse-formgrader` holding the service's api token)
apiVersion: apps/v1
kind: Deployment
metadata:
  name: dyncourse-formgrader
spec:
  replicas: 1
  selector:
    matchLabels: {app: dyncourse-formgrader}
  template:
    metadata:
      labels: {app: dyncourse-formgrader}
    spec:
      securityContext: {runAsUser: 1000, fsGroup: 100}
      containers:
        - name: formgrader
          image: dyncourse-instructor:0.2.0
          command: ["jupyterhub-singleuser", "--ServerApp.root_dir=/srv/dyncourse/grades"]
          env:
            - {name: JUPYTERHUB_SERVICE_NAME, value: formgrader}
            - {name: JUPYTERHUB_SERVICE_PREFIX, value: /services/formgrader/}
            - {name: JUPYTERHUB_SERVICE_URL, value: "http://0.0.0.0:8888"}
            - {name: JUPYTERHUB_API_URL, value: "http://hub:8081/hub/api"}
            - {name: JUPYTERHUB_CLIENT_ID, value: service-formgrader}
            - {name: JUPYTERHUB_DEFAULT_URL, value: /formgrader}
            - name: JUPYTERHUB_API_TOKEN
              valueFrom: {secretKeyRef: {name: dyncourse-formgrader, key: token}}
          ports: [{containerPort: 8888}]
          volumeMounts:
            - {name: grades, mountPath: /srv/dyncourse/grades}
            - {name: exchange, mountPath: /srv/nbgrader/exchange}
      volumes:
        - name: grades
          persistentVolumeClaim: {claimName: dyncourse-grades}
        - name: exchange
          persistentVolumeClaim: {claimName: nbgrader-exchange}
---
apiVersion: v1
kind: Service
metadata:
  name: dyncourse-formgrader
spec:
  selector: {app: dyncourse-formgrader}
  ports: [{port: 8888, targetPort: 8888}]
