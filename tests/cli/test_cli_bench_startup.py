"""``tlplan bench --startup`` end to end, on a small synthetic graph: its section replaces itself."""

from __future__ import annotations

from tlplan.bench_startup import BEGIN, END, carry_section, replace_section


def test_startup_bench_writes_its_section_into_the_report(tlplan, tmp_path):
    report = tmp_path / "benchmarks.md"
    report.write_text("# Benchmarks\n\nTable I stays.\n")
    args = ["bench", "--startup", "--nodes", "2000", "--runs", "1", "--workload", "phi1", "--output", report]
    args += ["--workdir", tmp_path / "work"]
    run = tlplan(*args, timeout=900)
    assert run.code == 0, run.stderr
    text = report.read_text()
    assert text.startswith("# Benchmarks\n\nTable I stays.\n") and text.count(BEGIN) == 1 and text.count(END) == 1
    assert "| supermarket | cold | python |" in text and "| supermarket | warm | python |" in text
    assert "| phi1 | cold |" in text and "J = h0's on 1/1" in text
    assert "| phi1 | zero |" in text and "| phi1 | paper |" in text  # auto against the kernel


def test_a_section_is_replaced_in_place():
    doc = replace_section("# B\n\nbefore\n", "## S\nold\n") + "after\n"
    again = replace_section(doc, "## S\nnew\n")
    assert again == f"# B\n\nbefore\n\n{BEGIN}\n## S\nnew\n{END}\nafter\n"


def test_a_regenerated_report_keeps_the_section(tmp_path):
    report = tmp_path / "benchmarks.md"
    report.write_text(replace_section("# Old Table I\n", "## S\nmeasured\n"))
    assert carry_section(report, "# New Table I\n") == f"# New Table I\n\n{BEGIN}\n## S\nmeasured\n{END}\n"
    assert carry_section(tmp_path / "none.md", "# New\n") == "# New\n"
