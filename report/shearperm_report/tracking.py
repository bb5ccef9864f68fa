"""Values read while a figure draws: a NaN, an empty CSV field or a JSON null that a figure reads is
recorded, with the file it came from, and becomes that figure's note (see html.render_figure).

CSV rows and JSON objects are loaded as Record (a dict that knows its file and place); reading a key that
is present with a non-finite or absent value, while a Watch is open, records it."""
import contextlib
import math

_watches = []  # the open Watch objects (innermost last)


class Watch:
    """What was read during one figure: {(file, place): set of rows (CSV) or None (JSON)} and free notes."""

    def __init__(self):
        self.bad = {}
        self.missing = []  # (file, text): inputs the figure wanted and did not find

    def note_missing(self, rel, text):
        if (rel, text) not in self.missing:
            self.missing.append((rel, text))


@contextlib.contextmanager
def watch():
    w = Watch()
    _watches.append(w)
    try:
        yield w
    finally:
        _watches.remove(w)


def note_missing(rel, text):
    """An input the drawing figure looked for and did not find (e.g. a paper value results.json lacks)."""
    if _watches:
        _watches[-1].note_missing(rel, text)


def bad_value(v):
    return v is None or (isinstance(v, float) and not math.isfinite(v))


class Record(dict):
    """A CSV row (row: its 1-based data row) or a JSON object (place: its path, e.g. 'y.k0_darcy')."""
    __slots__ = ("file", "place", "row")

    def _seen(self, key, value):
        if _watches and bad_value(value):
            if self.row is not None:
                _watches[-1].bad.setdefault((self.file, f"column {key}"), set()).add(self.row)
            else:
                _watches[-1].bad.setdefault((self.file, f"{self.place}{key}"), set())
        return value

    def get(self, key, default=None):
        if key in self:
            return self._seen(key, dict.__getitem__(self, key))
        return default

    def __getitem__(self, key):
        return self._seen(key, dict.__getitem__(self, key))


def record(values, file, place="", row=None):
    r = Record(values)
    r.file, r.place, r.row = file, place, row
    return r


def tracked_json(value, file, place=""):
    """A parsed JSON document with every object a Record of `file`."""
    if isinstance(value, dict):
        return record({k: tracked_json(v, file, f"{place}{k}.") for k, v in value.items()}, file, place)
    if isinstance(value, list):
        return [tracked_json(v, file, f"{place[:-1] if place.endswith('.') else place}[{i}].") for i, v in enumerate(value)]
    return value


def rows_text(rows):
    rows = sorted(rows)
    shown = ", ".join(str(r) for r in rows[:5]) + (", …" if len(rows) > 5 else "")
    return f"{len(rows)} row{'s' if len(rows) != 1 else ''} (data row {shown})"
