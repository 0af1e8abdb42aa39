"""Warnings: propositions that occur in one place only."""


def test_no_warnings_for_the_example(files, base):
    assert files.load(base).warnings == []


def test_unused_label(files, base):
    p = files.load(base.replace("bread_bakery: [[2, 2]]}", "bread_bakery: [[2, 2]], milk: [[1, 1]]}"))
    assert p.warnings == [
        "problem.yaml:4: environment.labels.milk: proposition 'milk' is not used by the formula or any relaxation"
    ]


def test_rule_target_not_a_label(files, base):
    p = files.load(base.replace("bread_bakery: [[2, 2]]}", "bakery: [[2, 2]]}"))
    assert p.warnings == [
        "problem.yaml:4: environment.labels.bakery: proposition 'bakery' is not used by the formula or any relaxation",
        "problem.yaml:8: relaxations[0].to: proposition 'bread_bakery' is not a label of the environment "
        "(the rule never applies)",
    ]


def test_rule_source_not_in_formula(files, base):
    p = files.load(base.replace("from: ice_cream_s, to: null", "from: milk, to: null"))
    assert p.warnings == [
        "problem.yaml:9: relaxations[1].from: proposition 'milk' does not occur in the formula (the rule never applies)"
    ]


def test_formula_prop_without_label_or_rule(files, base):
    p = files.load(base.replace("F ice_cream_s", "F ice_cream_s & F milk"))
    assert p.warnings == [
        "problem.yaml:6: formula: proposition 'milk' is not a label of the environment and no "
        "relaxation rewrites it (it never holds)"
    ]


def test_formula_prop_rewritten_by_a_rule_is_fine(files, base):
    # ice_cream_s has no label, but the deletion rule can read it
    p = files.load(base.replace("ice_cream_s: [[12, 3]], ", ""))
    assert p.warnings == []


def test_random_label_counts_as_label(files, base):
    text = base.replace("ice_cream_s: [[12, 3]], ", "").replace(
        "  start:", "  random_labels: {seed: 1, counts: {ice_cream_s: 2, junk: 1}}\n  start:"
    )
    p = files.load(text.replace("  - {from: ice_cream_s, to: null, cost: 12}\n", ""))
    assert p.warnings == [
        "problem.yaml:5: environment.random_labels.counts.junk: proposition 'junk' is not used "
        "by the formula or any relaxation"
    ]


def test_empty_label_list(files, base):
    p = files.load(base.replace("bread_bakery: [[2, 2]]}", "bread_bakery: []}"))
    assert p.warnings == [
        "problem.yaml:4: environment.labels.bread_bakery: proposition 'bread_bakery' has an "
        "empty list: it holds nowhere"
    ]


def test_duplicate_rule(files, base):
    p = files.load(base.replace("lambda:", "  - {from: bread_s, to: bread_bakery, cost: 2}\nlambda:"))
    assert p.warnings == [
        "problem.yaml:10: relaxations[2]: a rule from 'bread_s' to 'bread_bakery' is already "
        "given as relaxations[0] (the cheaper one is used)"
    ]


def test_wfse_warnings(files):
    p = files.load("""\
        environment:
          grid: {size: [5, 5]}
          labels: {a: [[1, 1]]}
          start: [0, 0]
        formula: F a
        relaxations:
          wfse: {states: [0], initial: 0, final: [0],
                 transitions: [{src: 0, dst: 0, from: c, to: d, cost: 1}]}
        """)
    assert p.warnings == [
        "problem.yaml:8: relaxations.wfse.transitions[0].from: proposition 'c' does not occur in the formula "
        "(the rule never applies)",
        "problem.yaml:8: relaxations.wfse.transitions[0].to: proposition 'd' is not a label of the environment "
        "(the rule never applies)",
    ]


def test_tag_labels_count_by_name(files, tmp_path):
    (tmp_path / "m.pbf").write_bytes(b"")
    p = files.load(
        "environment:\n  osm: {file: m.pbf}\n  labels: {fuel: {tags: {amenity: fuel}}}\n  start: 1\nformula: F fuel\n"
    )
    assert p.warnings == []
