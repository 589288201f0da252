"""Reading a motion table (slosh.case.motion_table): what is accepted, and errors that name the row by
its line in the file and the reason without quoting the file."""

from __future__ import annotations

import pytest
from slosh.case.motion_table import read_motion_table


@pytest.mark.parametrize(
    "text",
    [
        "t_s,x_m\n0,0.5\n1,-2e-3\n",
        "\ufefft_s,x_m\r\n0,0.5\r\n1,-2e-3\r\n",
        "\n  \nt_s , x_m\n\n 0 , .5\n , \n1,-2E-3",
        't_s,"x_m"\n"0","0.5"\n1,-0.002\n',
    ],
    ids=["plain", "byte order mark and CRLF", "blank lines, spaces and a row of empty cells", "quoted"],
)
def test_tables_written_in_different_ways_read_the_same(tmp_path, text):
    path = tmp_path / "motion.csv"
    path.write_text(text, encoding="utf-8", newline="")
    table = read_motion_table(path)
    assert list(table) == ["t_s", "x_m"]
    assert table["t_s"].tolist() == [0.0, 1.0] and table["x_m"].tolist() == [0.5, -0.002]


@pytest.mark.parametrize(
    ("text", "reason"),
    [
        ("t_s,x_m\n0,0\n\n1,hunter2\n", "row 4 is not 2 numbers"),
        ("t_s,x_m\n0,0\n1\n2,hunter2\n", "row 3 is not 2 numbers"),
        ("t_s,x_m\n0,0\n1,1,hunter2\n", "row 3 is not 2 numbers"),
        ("t_s,x_m\n0,0\n1,\n", "row 3 is not 2 numbers"),
        ("t_s,x_m\n0,0\n\n1,1e400\n", "not a CSV table of numbers: row 4 holds a value that is not finite"),
        ("t_s,x_m\n0,0\n1,nan\n", "row 3 holds a value that is not finite"),
        ("t_s,x_m\n0,0\n2,0\n\n1,0\n", "t_s must strictly increase, and does not at row 5"),
    ],
    ids=["a word after a blank line", "a short row", "a long row", "an empty cell", "an overflow", "NaN", "time"],
)
def test_an_error_names_the_line_and_never_quotes_the_file(tmp_path, text, reason):
    path = tmp_path / "motion.csv"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(ValueError) as err:
        read_motion_table(path)
    assert str(path) in str(err.value) and reason in str(err.value)
    assert "hunter2" not in str(err.value)
