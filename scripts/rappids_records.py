"""Reading rappids-bench records: the one Python module the scripts share
to load what a run directory holds (plots, paper effects, nightly
comparison, difficulty report, paper reproduction).

A run directory holds its records in episodes.jsonl, or only gzipped as
episodes.jsonl.gz (committed results); run.json (the resolved suite and
provenance), summary.json and, when the run kept frames, frames.csv.gz.
JSON-lines files (records, scenes.jsonl, the nightly history) are read by
read_json_lines: plain or gzip, one JSON object per line, blank lines
skipped. Every error is a RecordError naming the file (and the 1-based
line).

The measured timings (planner latency, planner stage times) are the only
fields that differ between two runs of the same episode; deterministic_view()
strips them, as the C++ deterministic_view (bench/harness/suite_run.hpp) does.
"""
import csv
import gzip
import json
import os

RECORD_TIMING_FIELDS = ("latency_cpu_s", "planner_stage_wall_s")

# The end causes in the order of kAllEndCauses (metrics/end_cause.hpp), each
# with the end it belongs to (None: "unknown", the cause of v1 records).
# scripts/test_gallery_scripts.py checks this list against metrics/end_cause.cpp.
END_CAUSES = (
    ("reached", "reached"),
    ("near-unchecked", "collision"), ("outside-fov", "collision"), ("occluded", "collision"),
    ("never-observed", "collision"), ("tracking", "collision"), ("checker-miss", "collision"),
    ("ground", "collision"), ("holding", "collision"), ("unexplained", "collision"),
    ("stuck", "timeout"), ("loitering", "timeout"), ("slow", "timeout"),
    ("flipped", "diverged"), ("out-of-bounds-x", "diverged"), ("out-of-bounds-y", "diverged"),
    ("below-ground", "diverged"), ("above-ceiling", "diverged"), ("non-finite", "diverged"),
    ("error", "error"),
    ("unknown", None),
)
CAUSE_ORDER = tuple(name for name, _ in END_CAUSES)
FRAME_TIMING_FIELDS = ("latency_cpu_s", "latency_wall_s")


class RecordError(ValueError):
    """A run directory's records cannot be read; the message names file and line."""


def episodes_path(run_dir):
    """DIR/episodes.jsonl, else DIR/episodes.jsonl.gz, else None."""
    plain = os.path.join(run_dir, "episodes.jsonl")
    if os.path.isfile(plain):
        return plain
    packed = plain + ".gz"
    return packed if os.path.isfile(packed) else None


def _open_text(path):
    """A text file, gunzipped when its name ends in .gz."""
    opener = gzip.open if path.endswith(".gz") else open
    return opener(path, "rt", encoding="utf-8", newline="")


def read_json_lines(path):
    """[(line number, object)] of a JSON-lines file (plain or .gz)."""
    out = []
    try:
        with _open_text(path) as f:
            for lineno, line in enumerate(f, start=1):
                if not line.strip():
                    continue
                try:
                    r = json.loads(line)
                except json.JSONDecodeError as e:
                    raise RecordError(f"{path}:{lineno}: malformed JSON: {e}")
                if not isinstance(r, dict):
                    raise RecordError(f"{path}:{lineno}: not a JSON object")
                out.append((lineno, r))
    except FileNotFoundError:
        raise RecordError(f"{path}: no such file")
    except (OSError, EOFError, UnicodeDecodeError) as e:
        raise RecordError(f"{path}: cannot read: {e}")
    return out


def _numbered_records(run_dir, required):
    """(path, [(line number, record)]) of the run's records."""
    path = episodes_path(run_dir)
    if path is None:
        if required:
            raise RecordError(os.path.join(run_dir, "episodes.jsonl") + ": no such file (nor .gz)")
        return None, []
    return path, read_json_lines(path)


def read_json(path):
    """One JSON object from a file, plain or .gz (run.json, summary.json, an
    episode file of `fly`, `replay --frames` or `gallery`)."""
    try:
        with _open_text(path) as f:
            doc = json.load(f)
    except FileNotFoundError:
        raise RecordError(f"{path}: no such file")
    except IsADirectoryError:
        raise RecordError(f"{path}: is a directory, expected a JSON file")
    except json.JSONDecodeError as e:
        raise RecordError(f"{path}: malformed JSON: {e}")
    except (OSError, EOFError, UnicodeDecodeError) as e:
        raise RecordError(f"{path}: cannot read: {e}")
    if not isinstance(doc, dict):
        raise RecordError(f"{path}: not a JSON object")
    return doc


def read_run(run_dir):
    """DIR/run.json: the resolved suite ("suite") and provenance of the run."""
    path = os.path.join(run_dir, "run.json")
    doc = read_json(path)
    if not isinstance(doc.get("suite"), dict):
        raise RecordError(f"{path}: not a rappids-bench run (no \"suite\" object)")
    return doc


def read_summary(run_dir):
    """DIR/summary.json: its "groups" (one per variant and scene set) and comparisons."""
    path = os.path.join(run_dir, "summary.json")
    doc = read_json(path)
    if not isinstance(doc.get("groups"), list):
        raise RecordError(f"{path}: not a rappids-bench summary (no \"groups\" list)")
    return doc


def frame_columns(run_dir, names):
    """Only the named columns of DIR/frames.csv.gz, streamed: {name: [str]}
    (NaN is "", rows in file order), without holding the other columns or a
    dict per row (a main-job run has about 800 k frames). {} if the run has
    no frames file; RecordError naming the file when it cannot be read or a
    column is missing."""
    path = os.path.join(run_dir, "frames.csv.gz")
    if not os.path.isfile(path):
        return {}
    try:
        with _open_text(path) as f:
            reader = csv.reader(f)
            header = next(reader, None)
            if header is None:
                raise RecordError(f"{path}: empty (no header line)")
            missing = [n for n in names if n not in header]
            if missing:
                raise RecordError(f"{path}: no column {', '.join(missing)}")
            index = [header.index(n) for n in names]
            columns = [[] for _ in names]
            for lineno, row in enumerate(reader, start=2):
                if len(row) != len(header):
                    raise RecordError(f"{path}:{lineno}: {len(row)} fields, the header has {len(header)}")
                for col, i in zip(columns, index):
                    col.append(row[i])
            return dict(zip(names, columns))
    except (OSError, EOFError, UnicodeDecodeError, csv.Error) as e:
        raise RecordError(f"{path}: cannot read: {e}")


def read_records(run_dir, required=True):
    """The run's records, in file order. With required=False a directory
    without records gives []; otherwise RecordError."""
    return [r for _, r in _numbered_records(run_dir, required)[1]]


def records_by_key(run_dir):
    """{key: record}; every record needs a string "key", keys are unique."""
    path, numbered = _numbered_records(run_dir, True)
    by_key = {}
    for lineno, r in numbered:
        key = r.get("key")
        if not isinstance(key, str):
            raise RecordError(f"{path}:{lineno}: a record without a string \"key\"")
        if key in by_key:
            raise RecordError(f"{path}:{lineno}: duplicate key {key!r}")
        by_key[key] = r
    return by_key


def deterministic_view(record):
    """The record without its measured timings."""
    r = {k: v for k, v in record.items() if k not in RECORD_TIMING_FIELDS}
    if isinstance(r.get("frames"), list):
        r["frames"] = [{k: v for k, v in f.items() if k not in FRAME_TIMING_FIELDS}
                       if isinstance(f, dict) else f for f in r["frames"]]
    return r


def cause_of(record):
    """The record's end cause; "unknown" for v1 records (no "cause")."""
    c = record.get("cause")
    return c if isinstance(c, str) else "unknown"


def causes_moved(counts_a, counts_b):
    """"+5 outside-fov, -3 stuck": the end causes (all but "reached") whose
    counts differ between A and B, largest change first, ties in cause order;
    "none" if none. The same text as the C++ tables' "causes moved (A - B)"
    column (metrics/report_tables.cpp, causes_moved). Causes not in
    CAUSE_ORDER come after the known ones, by name."""
    names = [c for c in CAUSE_ORDER] + sorted((set(counts_a) | set(counts_b)) - set(CAUSE_ORDER))
    moved = [(counts_a.get(c, 0) - counts_b.get(c, 0), i, c) for i, c in enumerate(names) if c != "reached"]
    moved = [m for m in moved if m[0] != 0]
    moved.sort(key=lambda m: (-abs(m[0]), m[1]))
    return ", ".join("%+d %s" % (d, c) for d, _, c in moved) if moved else "none"
