"""The training config: the paper's defaults, a YAML file, and errors that say where."""

import pytest

import net


def test_the_defaults_are_the_papers():
    config = net.TrainingConfig()
    assert (config.hidden, config.slope, config.init_range) == (8, 1.0, 0.5)
    assert (config.learning_rate, config.momentum, config.iterations) == (0.2, 0.9, 30000)
    assert (config.combine, config.rehearse) == ("max", False)


def test_a_yaml_file_sets_fields_and_overrides_win(tmp_path):
    path = tmp_path / "config.yaml"
    path.write_text("hidden: 12\nlearning_rate: 1e-1\nrehearse: true\ncombine: mean\n")
    config = net.load_config(path, {"hidden": 4})
    assert (config.hidden, config.learning_rate, config.rehearse, config.combine) == (
        4,
        0.1,
        True,
        "mean",
    )


def test_an_empty_file_is_the_defaults(tmp_path):
    path = tmp_path / "config.yaml"
    path.write_text("# nothing\n")
    assert net.load_config(path) == net.TrainingConfig()


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("hidden: 8\nmomentun: 0.5\n", r":2: unknown key 'momentun'; did you mean 'momentum'\?"),
        ("momentum: 1.5\n", r":1: momentum: Input should be less than 1; momentum is the momentum"),
        ("combine: product\n", r":1: combine: Input should be 'max', 'mean', 'sum-clipped' or 'steps'"),
        ("hidden: [8\n", r":2: not valid YAML"),
        ("- hidden\n", r":1: a config is a mapping"),
    ],
)
def test_a_bad_file_says_where_and_what(tmp_path, text, message):
    path = tmp_path / "config.yaml"
    path.write_text(text)
    with pytest.raises(net.ConfigError, match=message) as caught:
        net.load_config(path)
    assert str(caught.value).startswith(str(path))
    assert caught.value.exit_code == 2


def test_a_bad_override_is_named_as_such():
    with pytest.raises(net.ConfigError, match=r"^settings: hidden: Input should be greater"):
        net.load_config(None, {"hidden": 0})


def test_a_missing_file_is_a_clear_error(tmp_path):
    with pytest.raises(net.ConfigError, match="cannot read the file"):
        net.load_config(tmp_path / "nope.yaml")
