"""Errors raise zeroset.Error with the command line's message, file:line:col and all."""
import subprocess

import pytest

from conftest import BINARY

BAD_EQUATION = """[[object]]
equation = "x^2 + y^^2 - 1"
bounds = { sphere = 2 }
"""


def test_a_bad_equation_raises_with_its_column(zeroset, tmp_path):
    scene = zeroset.load(BAD_EQUATION)
    with pytest.raises(zeroset.InputError) as caught:
        scene.render(width=8, height=8)
    error = caught.value
    assert isinstance(error, zeroset.Error) and isinstance(error, ValueError)
    # Line 2, column 21: the second '^' inside the quoted equation.
    assert (error.file, error.line, error.column) == ("<string>", 2, 21)
    assert str(error).startswith("<string>:2:21: error: expected an expression after '^'")
    assert str(error).splitlines()[1:] == ["    x^2 + y^^2 - 1", "            ^"]
    # The same message as the command line prints for the file, but for the file's name.
    path = tmp_path / "bad.toml"
    path.write_text(BAD_EQUATION)
    cli = subprocess.run([BINARY, "render", str(path), "-o", str(tmp_path / "bad.png")],
                         capture_output=True, text=True)
    assert cli.returncode == 2
    with pytest.raises(zeroset.InputError) as from_file:
        zeroset.load(str(path)).render(width=8, height=8)
    assert str(from_file.value) == cli.stderr.rstrip("\n")
    assert str(from_file.value).startswith(f"{path}:2:21: error:")


def test_a_bad_key_raises_at_load(zeroset):
    with pytest.raises(zeroset.InputError, match=r"^<string>:2:1: error: unknown key 'widht' in \[render\] \(did you mean 'width'\?\)"):
        zeroset.load("[render]\nwidht = 3\n")


def test_a_missing_file_is_named(zeroset):
    with pytest.raises(zeroset.Error, match=r"^no/such/scene\.toml: error: cannot open"):
        zeroset.load("no/such/scene.toml")


def test_bad_options_raise_as_the_flags_do(zeroset):
    scene = zeroset.load(BAD_EQUATION.replace("y^^2", "y^2"))
    with pytest.raises(zeroset.InputError, match="unknown strategy 'sturn'.*did you mean 'sturm'"):
        scene.render(strategy="sturn")
    with pytest.raises(zeroset.InputError, match="--strategies: error: unknown strategy"):
        zeroset.compare(scene, strategies=["nope"])
    with pytest.raises(zeroset.InputError, match="--sweep: error"):
        zeroset.compare(scene, strategies=["march-bisect"], sweep="step=")


@pytest.mark.parametrize("keyword, value, message", [
    ("width", 0, "width: error: width must be in [1, 16384], got 0"),
    ("height", 16385, "height: error: height must be in [1, 16384], got 16385"),
    ("samples", 0, "samples: error: samples must be in [1, 1024], got 0"),
    ("threads", -1, "threads: error: threads must be in [1, 1024], got -1"),
    ("precision", "quad", 'precision: error: precision is "float" or "double", got "quad"'),
])
def test_keywords_are_checked_as_the_flags_are(zeroset, keyword, value, message):
    # The command line's ranges (app/commands.h): a width of 0 once gave an empty image.
    scene = zeroset.load(BAD_EQUATION.replace("y^^2", "y^2"))
    with pytest.raises(zeroset.InputError) as render_error:
        scene.render(**{keyword: value})
    assert str(render_error.value) == message
    with pytest.raises(zeroset.InputError) as compare_error:
        zeroset.compare(scene, strategies=["sturm"], **{keyword: value})
    assert str(compare_error.value) == message
    with pytest.raises(zeroset.InputError, match=r"^repeat: error: repeat must be in \[1, 100\], got 0$"):
        zeroset.compare(scene, strategies=["sturm"], repeat=0)
