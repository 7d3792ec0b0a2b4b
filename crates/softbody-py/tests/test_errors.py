"""Bad files and scenes: clear errors that say what and where."""

import pytest

import softbody


def test_a_missing_scene_file_names_it(tmp_path):
    with pytest.raises(ValueError, match="nowhere.json"):
        softbody.Scene.load(tmp_path / "nowhere.json")


def test_broken_json_names_the_line(tmp_path):
    path = tmp_path / "broken.json"
    path.write_text('{"bodies": [\n  {"blueprint": {"builtin": "human"}},\n  oops\n]}')
    with pytest.raises(ValueError, match=r"broken.json: line 3"):
        softbody.Scene.load(path)


def test_a_bad_field_is_named_by_its_path():
    with pytest.raises(ValueError, match=r"bodies\[1\]\.stiffness"):
        softbody.Scene.from_dict(
            {
                "bodies": [{"blueprint": {"builtin": "human"}}, {"blueprint": {"builtin": "human"}, "stiffness": 7}],
                "steps": 1,
            }
        )
    with pytest.raises(ValueError, match="steps"):
        softbody.Scene.from_dict({"bodies": [{"blueprint": {"builtin": "human"}}]})


def test_values_json_cannot_hold_are_refused():
    with pytest.raises(ValueError, match="(?i)nan"):
        softbody.Scene.from_dict({"bodies": [{"blueprint": {"builtin": "human"}, "damping": float("nan")}], "steps": 1})
    with pytest.raises(TypeError, match="object"):
        softbody.Scene.from_dict({"bodies": [{"blueprint": object()}], "steps": 1})


def test_a_blueprint_file_that_is_not_one(tmp_path):
    path = tmp_path / "bad.txt"
    path.write_text("0120\n")
    with pytest.raises(ValueError, match="bad.txt"):
        softbody.Body.from_file(path)
    with pytest.raises(ValueError, match="missing.txt"):
        softbody.Body.from_file(tmp_path / "missing.txt")
    with pytest.raises(ValueError, match="garbage.png"):
        (tmp_path / "garbage.png").write_bytes(b"\x89PNG not really")
        softbody.Body.from_image(tmp_path / "garbage.png")
