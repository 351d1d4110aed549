"""The columns of a ricimaf-sim CSV by name, for the plotting scripts beside this file."""
import csv


def read_columns(path):
    """{column name: list of floats} of a CSV with a header row (inf and nan as float() reads them)."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    head, data = rows[0], rows[1:]
    return {name: [float(r[i]) for r in data] for i, name in enumerate(head)}
