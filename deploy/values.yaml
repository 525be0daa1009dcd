# Zero to JupyterHub (the `jupyterhub` Helm chart) for a class that outgrows one server.
#   helm upgrade --install dyncourse jupyterhub/jupyterhub --values deploy/values.yaml
# The same behaviour as `dyncourse hub`: students and instructors are hub groups; students get the
# student image (no answers, no formgrader), instructors the instructor image; formgrader is a hub
# service only the instructors group reaches; nbgrader's exchange is a shared volume.  See deploy/README.md.
hub:
  config:
    JupyterHub:
      # LTI 1.3 from the LMS (jupyterhub-ltiauthenticator); for OAuth use GenericOAuthenticator instead.
      authenticator_class: ltiauthenticator.lti13.auth.LTI13Authenticator
    LTI13Authenticator:
      issuer: "https://canvas.instructure.com"
      authorize_url: "https://lms.example.edu/api/lti/authorize_redirect"
      jwks_endpoint: "https://lms.example.edu/api/lti/security/jwks"
      client_id: ["REPLACE-WITH-THE-LTI-DEVELOPER-KEY"]
      username_key: "email"
  loadRoles:
    formgraders:
      description: "Instructors reach formgrader"
      groups: [instructors]
      scopes: ["access:services!service=formgrader", "read:services", "list:services"]
  services:
    formgrader:
      url: "http://dyncourse-formgrader:8888"
      oauth_no_confirm: true
  extraVolumes:
    - name: dyncourse-uids
      configMap:
        name: dyncourse-uids  # {"student_id": uid, ...}: one uid per person, written from the roster
  extraVolumeMounts:
    - name: dyncourse-uids
      mountPath: /etc/dyncourse
  extraConfig:
    dyncourse: |
      import json

      def dyncourse_pre_spawn(spawner):
          groups = {g.name for g in spawner.user.groups}
          if "instructors" in groups:
              spawner.image = "dyncourse-instructor:0.2.0"
          elif "students" not in groups:
              raise RuntimeError(f"{spawner.user.name} is in neither group of the class: no server")
          # every person runs as a uid of their own, so that collect can read who owns a submission
          with open("/etc/dyncourse/uids.json") as fh:
              spawner.uid = int(json.load(fh)[spawner.user.name])
          spawner.fs_gid = 100

      c.KubeSpawner.pre_spawn_hook = dyncourse_pre_spawn
singleuser:
  image:
    name: dyncourse-student
    tag: "0.2.0"
  defaultUrl: /lab
  cmd: jupyterhub-singleuser
  memory:
    guarantee: 512M
    limit: 2G
  cpu:
    limit: 1
  storage:
    extraVolumes:
      - name: exchange
        persistentVolumeClaim:
          claimName: nbgrader-exchange  # ReadWriteMany (NFS): the one exchange every pod shares
    extraVolumeMounts:
      - name: exchange
        mountPath: /srv/nbgrader/exchange
