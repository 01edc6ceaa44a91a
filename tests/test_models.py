"""The model registry (swarmsearch.models): one adapter per scenario kind, found from a scenario."""

import pytest

import swarmsearch as ss
from swarmsearch import models


def test_every_kind_has_its_adapter_and_the_lane_is_the_default():
    assert models.KINDS == ("lane", "land-puca")
    for kind in models.KINDS:
        adapter = models.adapter(kind)
        assert adapter.kind == kind and adapter.found and adapter.total and adapter.title
    assert models.of(ss.scenarios.load("surf-zone-thesis")).kind == "lane"
    assert models.of(ss.scenarios.load("land-puca-thesis")).kind == "land-puca"
    assert models.of({"fleet": {"vehicles": 3}}).kind == "lane"  # no kind: the lane
    assert models.manifest_kind({"content": {"scenario": {}}}) == "lane"  # a folder from before land studies


def test_an_unknown_kind_is_a_scenario_error():
    with pytest.raises(ss.ScenarioError):
        models.of(ss.scenarios.load("surf-zone-thesis").set("kind", "sea-floor"))
    with pytest.raises(KeyError):
        models.adapter("sea-floor")


def test_results_know_the_count_of_objects_to_find():
    lane = ss.run(ss.scenarios.load("surf-zone-thesis").set("mission.duration_s", 600), replications=2, seed=1)
    land = ss.run(ss.scenarios.load("land-puca-thesis").set("mission.duration_s", 600), replications=2, seed=1)
    assert lane.to_find == lane.threats == 57
    assert land.to_find == land.target_count == 20 and not hasattr(land, "threats")
