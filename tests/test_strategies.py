"""Search strategies (issue #26) end to end: each policy runs through the package, a key of
another policy is refused with its path, the resolved scenario keeps a strategy's keys, the
bundled study validates and its strategy axis reads in labels."""

from __future__ import annotations

import pytest

import swarmsearch as ss


def thesis(**search) -> ss.Scenario:
    sc = ss.scenarios.load("surf-zone-thesis").set("mission.duration_s", 1800).set("fleet.vehicles", 10)
    for key, value in search.items():
        sc = sc.set(f"search.{key}", value)
    return sc


@pytest.mark.parametrize("search", [{"policy": "levy", "levy_mu": 2.5, "turn_range_deg": 180},
                                    {"policy": "crw", "turn_sd_deg": 30}, {"policy": "spiral"}])
def test_each_strategy_runs_and_is_repeatable(search):
    a = ss.run(thesis(**search), replications=3, seed=4)
    b = ss.run(thesis(**search), replications=3, seed=4)
    assert a.summary.equals(b.summary)
    assert a.summary["identified"].sum() > 0
    # its own streams: not the random search's bits
    assert not a.summary.equals(ss.run(thesis(), replications=3, seed=4).summary)


def test_a_key_of_another_policy_is_refused_with_its_path():
    with pytest.raises(ss.ScenarioError) as err:
        ss.run(thesis(levy_mu=2.0), replications=1)
    assert "search.levy_mu" in err.value.paths()
    assert 'search.policy = "levy"' in str(err.value)
    with pytest.raises(ss.ScenarioError) as err:
        ss.run(thesis(policy="levy", levy_mu=4), replications=1)
    assert "search.levy_mu" in err.value.paths()


def test_the_resolved_scenario_keeps_the_strategys_keys():
    resolved = thesis(policy="crw").resolved().to_dict()
    assert resolved["search"]["turn_sd_deg"] == 45.0 and "levy_mu" not in resolved["search"]
    assert "turn_sd_deg" not in thesis().resolved().to_dict()["search"]


def test_the_bundled_strategies_study_validates_and_labels_its_strategies():
    from swarmsearch.labels import format_value
    from swarmsearch.study import load_study

    study = load_study("search-strategies").validate()
    assert len(study.cells) == 2 * 3 * 8
    policies = [v["policy"] for v in study.axes[2].values]
    assert policies == ["random", "levy", "levy", "levy", "levy", "crw", "spiral", "lawnmower"]
    assert format_value("search", study.axes[2].values[1]) == "levy (levy_mu 1.5, turn_range_deg 180)"
    assert format_value("search", {"policy": "spiral"}) == "spiral"
