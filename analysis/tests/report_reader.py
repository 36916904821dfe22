"""Reads a written report back: the HTML tables' number cells, the <img> sources, summary.json and summary.csv."""

import csv
import json
from html.parser import HTMLParser


class _Cells(HTMLParser):
    def __init__(self):
        super().__init__()
        self.cells = []  # dicts: attributes of a <td data-stat> plus its text
        self.images = []
        self.table_heads = []  # (table class, [th texts])
        self._cell = None
        self._th = None
        self._table = None

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        if tag == "td" and "data-stat" in attrs:
            self._cell = dict(attrs, text="")
        elif tag == "th":
            self._th = ""
        elif tag == "table":
            self._table = (attrs.get("class", ""), [])
            self.table_heads.append(self._table)
        elif tag == "img":
            self.images.append(attrs.get("src"))

    def handle_endtag(self, tag):
        if tag == "td" and self._cell is not None:
            self.cells.append(self._cell)
            self._cell = None
        elif tag == "th" and self._th is not None:
            if self._table is not None:
                self._table[1].append(self._th)
            self._th = None

    def handle_data(self, data):
        if self._cell is not None:
            self._cell["text"] += data
        if self._th is not None:
            self._th += data


def read_html(path):
    parser = _Cells()
    parser.feed(path.read_text(encoding="utf-8"))
    return parser


def read_json(out_dir):
    return json.loads((out_dir / "summary.json").read_text(encoding="utf-8"))


def read_csv(out_dir):
    with open(out_dir / "summary.csv", encoding="utf-8", newline="") as f:
        return list(csv.DictReader(f))
