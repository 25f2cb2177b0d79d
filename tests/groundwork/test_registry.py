import pytest

from groundwork.errors import UnknownNameError
from groundwork.registry import Registry


def test_entries_load_lazily_and_unknown_names_list_the_known():
    registry = Registry("importer", {"csv": "csv:reader"})
    registry.register("json", "json:loads")
    assert registry.names() == ("csv", "json")
    assert registry.load("json")("[1]") == [1]
    with pytest.raises(UnknownNameError) as error:
        registry.load("jsn")
    assert str(error.value) == "unknown importer 'jsn'; did you mean 'json'? (known: csv, json)"
    assert error.value.exit_code == 2


def test_an_entry_must_name_module_and_attribute():
    with pytest.raises(ValueError, match="module:attribute"):
        Registry("robot", {}).register("r2", "sim.r2")
