"""rgdsl.plugins: entry-point discovery, name checks, loading and the base-class check.

The first tests hand the module entry points made by hand (``importlib.metadata.EntryPoint``
objects), so each case is exactly what it says; the last ones install a throw-away
distribution on sys.path and go through the real discovery.
"""

from __future__ import annotations

import json
from importlib.metadata import EntryPoint
from pathlib import Path

import pytest
from plugin_dist import install

from rgdsl import plugins
from rgdsl.diag import PluginError
from rgdsl.search import SearchBackend, available_backends, get_backend

GROUP = "rgdsl.search_backends"


@pytest.fixture
def registered(monkeypatch: pytest.MonkeyPatch):
    """``registered(*(name, value))``: the only entry points the module sees (search backends)."""

    def use(*pairs: tuple[str, str]) -> None:
        eps = [EntryPoint(name, value, GROUP) for name, value in pairs]
        monkeypatch.setattr(
            plugins, "entry_points", lambda group: [e for e in eps if e.group == group]
        )

    return use


def test_available_lists_plugins_without_importing_them(registered) -> None:
    registered(("fine", "json:JSONDecoder"), ("broken", "no_such_module_anywhere:Thing"))
    found = plugins.available(GROUP)
    assert sorted(found) == ["broken", "fine"]
    assert found["broken"].value == "no_such_module_anywhere:Thing"


def test_a_name_that_is_not_an_identifier_is_ignored_with_a_warning(registered) -> None:
    registered(("my-backend", "json:JSONDecoder"), ("ok", "json:JSONDecoder"))
    with pytest.warns(UserWarning, match=r"ignoring plug-in 'my-backend' \(json:JSONDecoder\)"):
        found = plugins.available(GROUP)
    assert sorted(found) == ["ok"]


def test_two_plugins_with_one_name_are_an_error_naming_both(registered) -> None:
    registered(("fast", "pkg_a.search:Fast"), ("fast", "pkg_b.search:Fast"))
    with pytest.raises(PluginError) as err:
        plugins.available(GROUP)
    message = str(err.value)
    assert "'fast'" in message and "pkg_a.search:Fast" in message and "pkg_b.search:Fast" in message
    assert "Uninstall one of them" in message


def test_the_same_plugin_seen_twice_is_one_plugin(registered) -> None:
    # one distribution on two sys.path entries lists the same entry point twice
    registered(("fast", "json:JSONDecoder"), ("fast", "json:JSONDecoder"))
    assert list(plugins.available(GROUP)) == ["fast"]


def test_an_unknown_name_lists_the_installed_ones(registered) -> None:
    registered(("beta", "json:JSONDecoder"), ("alpha", "json:JSONDecoder"))
    with pytest.raises(
        PluginError,
        match=r"^'gamma' is not an installed search backend\. "
        r"Available: alpha, beta\.$",
    ):
        plugins.load(GROUP, "gamma")


def test_with_nothing_installed_the_error_says_none(registered) -> None:
    registered()
    with pytest.raises(PluginError, match=r"Available: none\.$"):
        plugins.load(GROUP, "gamma")


def test_a_plugin_that_fails_to_import_is_a_plugin_error_naming_it(registered) -> None:
    registered(("broken", "no_such_module_anywhere:Thing"))
    with pytest.raises(PluginError) as err:
        plugins.load(GROUP, "broken")
    assert str(err.value).startswith(
        "the search backend 'broken' (no_such_module_anywhere:Thing) failed to import: "
    )
    assert isinstance(err.value.__cause__, ModuleNotFoundError)


def test_a_missing_attribute_is_an_import_failure_too(registered) -> None:
    registered(("typo", "json:NoSuchName"))
    with pytest.raises(PluginError, match=r"'typo' \(json:NoSuchName\) failed to import"):
        plugins.load(GROUP, "typo")


def test_a_class_that_is_not_the_base_is_refused(registered) -> None:
    registered(("decoder", "json:JSONDecoder"))
    with pytest.raises(
        PluginError,
        match=r"^the search backend 'decoder' \(json:JSONDecoder\) "
        r"is not a SearchBackend$",
    ):
        plugins.load(GROUP, "decoder", base=SearchBackend)


def test_a_subclass_of_the_base_and_a_factory_function_load(registered) -> None:
    registered(("mcts", "rgdsl.search.mcts:MCTSSearch"), ("dumps", "json:dumps"))
    from rgdsl.search.mcts import MCTSSearch

    assert plugins.load(GROUP, "mcts", base=SearchBackend) is MCTSSearch
    # executor plug-ins are factories, not classes: the base check applies to classes only
    assert plugins.load(GROUP, "dumps", base=SearchBackend) is json.dumps


def test_an_unknown_group_calls_its_plugins_plugins(registered) -> None:
    with pytest.raises(PluginError, match=r"'x' is not an installed plug-in\."):
        plugins.load("rgdsl.no_such_group", "x")


# -- a real installed distribution ----------------------------------------------------------

#: a third-party backend: the random backend under another name, so it must pass the contract
PLUGIN_BACKEND = """
from rgdsl.search.random_search import RandomSearch

class ThirdParty(RandomSearch):
    name = "third_party"

class NotABackend:
    pass
"""


def test_an_installed_plugin_backend_is_found_and_loaded(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    install(
        tmp_path,
        monkeypatch,
        {GROUP: {"third_party": "rgdsl_third_party:ThirdParty"}},
        {"rgdsl_third_party": PLUGIN_BACKEND},
    )
    assert {"ghs", "mcts", "random", "third_party"} <= set(available_backends())
    cls = get_backend("third_party")
    assert cls.__name__ == "ThirdParty" and issubclass(cls, SearchBackend)


def test_an_installed_plugin_that_is_no_backend_is_refused(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    install(
        tmp_path,
        monkeypatch,
        {GROUP: {"odd": "rgdsl_third_party:NotABackend"}},
        {"rgdsl_third_party": PLUGIN_BACKEND},
    )
    with pytest.raises(PluginError, match=r"'odd' \(rgdsl_third_party:NotABackend\) is not a"):
        get_backend("odd")


def test_an_installed_plugin_may_not_take_a_builtin_name(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    install(
        tmp_path,
        monkeypatch,
        {GROUP: {"mcts": "rgdsl_third_party:ThirdParty"}},
        {"rgdsl_third_party": PLUGIN_BACKEND},
    )
    with pytest.raises(PluginError, match=r"two plug-ins are both called 'mcts'"):
        get_backend("mcts")
