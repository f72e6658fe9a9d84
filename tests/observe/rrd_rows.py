"""Reading a rerun recording back with rerun's own reader, row by row (test helper)."""

from __future__ import annotations

from pathlib import Path

from rerun.chunk import RrdReader


def rows_of(path: Path, entity: str) -> list[dict]:
    """Every logged row of ``entity`` as {column: value}, over all chunks, by step."""
    rows = []
    for chunk in RrdReader(path).stream():
        if chunk.entity_path != entity:
            continue
        batch = chunk.to_record_batch()
        cols = {n: batch.column(n) for n in batch.schema.names if n != "log_time"}
        for k in range(batch.num_rows):
            rows.append({n: c[k].as_py() for n, c in cols.items()})
    return sorted(rows, key=lambda r: r.get("step", -1))
