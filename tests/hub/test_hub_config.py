"""The generated JupyterHub configuration and the groups' Jupyter configurations (no hub, no root)."""

import json
import types

from traitlets.config import Config

from autograder.hub.config import FORMGRADER, ROSTER_SERVICE, configure_hub, write_jupyter_config
from autograder.hub.settings import HubSettings


def _settings(tmp_path, **kw):
    return HubSettings(state=tmp_path / "state", exchange=tmp_path / "exchange", instructors=["prof"],
                       grader="grader-x", instructor_python="/opt/inst/bin/python",
                       student_python="/opt/stud/bin/python", **kw)


def test_pam_localprocess_groups_and_roles(tmp_path):
    st = _settings(tmp_path)
    st.hub_dir.mkdir(parents=True)
    st.roster_file.write_text(json.dumps({"students": ["ada", "ben"]}))
    c = configure_hub(Config(), st)
    assert c.JupyterHub.authenticator_class == "pam"
    assert c.JupyterHub.spawner_class == "jupyterhub.spawner.LocalProcessSpawner"
    assert c.JupyterHub.ip == "127.0.0.1" and c.Spawner.ip == "127.0.0.1"
    assert c.Authenticator.allowed_users == {"ada", "ben", "prof"}
    assert c.JupyterHub.load_groups == {"instructors": {"users": ["prof"]}, "students": {"users": ["ada", "ben"]}}
    services = {s["name"]: s for s in c.JupyterHub.services}
    assert services[FORMGRADER]["user"] == "grader-x"
    assert services[FORMGRADER]["command"][0] == "/opt/inst/bin/jupyterhub-singleuser"
    assert services[FORMGRADER]["cwd"] == str(st.grades)
    roles = {r["name"]: r for r in c.JupyterHub.load_roles}
    # formgrader: the instructors group only, through the service's access scope
    assert [r["groups"] for r in roles.values() if f"access:services!service={FORMGRADER}" in r["scopes"]] == \
        [["instructors"]]
    assert roles[ROSTER_SERVICE]["services"] == [ROSTER_SERVICE]
    assert (st.hub_dir / "roster-token").stat().st_mode & 0o077 == 0


def test_demo_mode_uses_one_password(tmp_path):
    st = _settings(tmp_path, demo_password="letmein")
    st.hub_dir.mkdir(parents=True)
    c = configure_hub(Config(), st)
    assert c.JupyterHub.authenticator_class == "dummy"
    assert c.DummyAuthenticator.password == "letmein"


def _spawner(groups):
    user = types.SimpleNamespace(name="u", groups=[types.SimpleNamespace(name=g) for g in groups])
    return types.SimpleNamespace(user=user, cmd=None, environment={"KEEP": "1"})


def test_each_group_spawns_from_its_environment(tmp_path):
    st = _settings(tmp_path)
    st.hub_dir.mkdir(parents=True)
    hook = configure_hub(Config(), st).Spawner.pre_spawn_hook
    student, instructor = _spawner(["students"]), _spawner(["instructors", "students"])
    hook(student)
    hook(instructor)
    assert student.cmd == ["/opt/stud/bin/jupyterhub-singleuser"]
    assert student.environment["JUPYTER_CONFIG_PATH"] == str(st.jupyter_dir("students"))
    assert student.environment["KEEP"] == "1"
    assert instructor.cmd == ["/opt/inst/bin/jupyterhub-singleuser"]
    assert instructor.environment["JUPYTER_CONFIG_PATH"] == str(st.jupyter_dir("instructors"))
    nobody = _spawner([])
    try:
        hook(nobody)
    except RuntimeError as exc:
        assert "neither group" in str(exc)
    else:
        raise AssertionError("a user in neither group got a server")


def test_students_lose_formgrader_and_create_assignment(tmp_path):
    st = _settings(tmp_path)
    for group in ("students", "instructors"):
        write_jupyter_config(st, group)

    def read(group, name):
        return json.loads((st.jupyter_dir(group) / name).read_text())
    ext = {g: read(g, "jupyter_server_config.json")["ServerApp"]["jpserver_extensions"] for g in ("students",
                                                                                                   "instructors")}
    assert ext["students"]["nbgrader.server_extensions.formgrader"] is False
    assert ext["instructors"]["nbgrader.server_extensions.formgrader"] is True
    assert ext["students"]["nbgrader.server_extensions.assignment_list"] is True
    assert ext["students"]["nbgrader.server_extensions.validate_assignment"] is True
    off = read("students", "labconfig/page_config.json")["disabledExtensions"]
    assert off.get("@jupyter/nbgrader:create-assignment") and off.get("@jupyter/nbgrader:formgrader")
    assert "@jupyter/nbgrader:create-assignment" not in read("instructors", "labconfig/page_config.json")[
        "disabledExtensions"]
    ns = {"get_config": Config}
    exec((st.jupyter_dir("students") / "nbgrader_config.py").read_text(), ns)  # noqa: S102 - our own file
    assert ns["c"].Exchange.root == str(st.exchange) and ns["c"].CourseDirectory.course_id == st.course_id
