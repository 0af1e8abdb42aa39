"""Campaign files -> cells: crossing the axes, defaults from the problems, mistakes located."""

from __future__ import annotations

import pytest
from batch_support import write_campaign

from tlplan.batch.campaign import DEFAULT_ENGINE as ENGINE
from tlplan.batch.campaign import CampaignError, load_campaign


def keys(campaign):
    return [cell.key() for cell in campaign.cells]


def test_axes_cross_with_gamma_for_the_paper_heuristic_only(problems):
    path = write_campaign(problems, "problems: [plain.yaml]\nheuristics: [admissible, paper]\ngammas: [1, 4]\n")
    assert keys(load_campaign(path)) == [
        ("plain.yaml", "admissible", ENGINE, None, 1.0, None),
        ("plain.yaml", "paper", ENGINE, 1.0, 1.0, None),
        ("plain.yaml", "paper", ENGINE, 4.0, 1.0, None),
    ]


def test_open_values_come_from_each_problem(problems):
    campaign = load_campaign(write_campaign(problems, "problems: ['[pt]*.yaml']\n"))
    # plain.yaml asks for h0; tiny.yaml has lambda 2 and the default heuristic
    assert keys(campaign) == [
        ("plain.yaml", "zero", ENGINE, None, 1.0, None),
        ("tiny.yaml", "admissible", ENGINE, None, 2.0, None),
    ]
    paper = load_campaign(write_campaign(problems, "problems: [tiny.yaml]\nheuristics: paper\nlambdas: 1\n"))
    assert keys(paper) == [("tiny.yaml", "paper", ENGINE, 3.0, 1.0, None)]  # the problem's gamma


def test_seeds_apply_to_problems_with_random_labels(problems):
    text = "problems: [tiny.yaml, plain.yaml]\nseeds: '1:3:1'\nheuristics: zero\n"
    campaign = load_campaign(write_campaign(problems, text))
    assert [(c.problem, c.seed) for c in campaign.cells] == [
        ("tiny.yaml", 1),
        ("tiny.yaml", 2),
        ("tiny.yaml", 3),
        ("plain.yaml", None),
    ]
    assert len(campaign.warnings) == 1 and "plain.yaml has no random_labels" in campaign.warnings[0]


def test_explicit_cells_join_and_duplicates_run_once(problems):
    text = """\
problems: [plain.yaml]
time_limit: 5
cells:
  - {problem: plain.yaml}
  - {problem: tiny.yaml, heuristic: paper, gamma: 7, seed: 4, max_expanded: 10}
"""
    campaign = load_campaign(write_campaign(problems, text))
    assert keys(campaign) == [
        ("plain.yaml", "zero", ENGINE, None, 1.0, None),
        ("tiny.yaml", "paper", ENGINE, 7.0, 2.0, 4),
    ]
    assert [(c.time_limit, c.max_expanded) for c in campaign.cells] == [(5, None), (5, 10)]


def test_a_problem_that_does_not_load_becomes_failing_cells(problems):
    campaign = load_campaign(write_campaign(problems, "problems: [broken.yaml, plain.yaml]\nheuristics: [zero]\n"))
    broken, plain = campaign.cells
    assert "unknown key 'lambdaa'" in broken.error and broken.lam is None
    assert plain.error is None


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("problems: [nothing*.yaml]\n", "campaign.yaml:1: problems[0]: 'nothing*.yaml' matches no file"),
        ("problems: [plain.yaml]\ngamas: [1]\n", "campaign.yaml:2: unknown key 'gamas'"),
        ("problems: [plain.yaml]\ngammas: [1, -2]\n", "campaign.yaml:2: gammas[1]: expected a number >= 0"),
        ("problems: [plain.yaml]\nseeds: '1:x:1'\n", "campaign.yaml:2: seeds: expected an integer"),
        ("heuristics: [zero]\n", "campaign.yaml:1: a campaign needs problems:"),
        ("cells:\n  - {problem: gone.yaml}\n", "campaign.yaml:2: cells[0].problem: 'gone.yaml': no such problem"),
        ("- just a list\n", "campaign.yaml:1: expected a mapping"),
    ],
)
def test_mistakes_in_the_campaign_file_are_located(problems, text, message):
    with pytest.raises(CampaignError) as err:
        load_campaign(write_campaign(problems, text))
    assert message in str(err.value)


def test_the_shipped_campaign_resolves_every_cell():
    from pathlib import Path

    campaign = load_campaign(Path(__file__).resolve().parents[2] / "problems" / "campaign.yaml")
    assert not campaign.warnings and all(cell.error is None for cell in campaign.cells)
    assert {cell.heuristic for cell in campaign.cells} == {"admissible", "zero", "paper"}
    assert len(campaign.cells) == 5 * 5 + 2


def test_a_missing_campaign_file_says_so(tmp_path):
    with pytest.raises(CampaignError, match="no-such.yaml: no such campaign file"):
        load_campaign(tmp_path / "no-such.yaml")
