"""The answer parser: a model's text -> (image, row, col), or a named reason why not.

The paper asks for only "(image, row, col)"; models add text, brackets, JSON, spaces or several
tuples. Accepted: the last 3-tuple of integers in the text, in () [] or {} brackets or bare
"a, b, c"; a JSON object with image/row/col (or col/column) keys; a JSON list of three integers.
Several different tuples: the last one is the answer (models that reason first put their final
answer last). Refused, with the reason recorded as the attempt's failure reason:
  unparsable     no tuple of three integers found;
  bad_image      the image index is not 0..n_images-1;
  out_of_range   the row or column lies outside the image.
(The authors' parser kept the image and the row and dropped the column.)
"""
from __future__ import annotations

import json
import re
from dataclasses import dataclass

_INT = r"[-+]?\d+"
_TUPLE = re.compile(rf"[\(\[\{{]?\s*({_INT})\s*[,;]\s*({_INT})\s*[,;]\s*({_INT})\s*[\)\]\}}]?")
_JSON_OBJ = re.compile(r"\{[^{}]*\}")


class AnswerError(ValueError):
    def __init__(self, reason: str, message: str):
        super().__init__(message)
        self.reason = reason


@dataclass(frozen=True)
class Answer:
    image: int
    row: int
    col: int


def _from_json(text: str) -> tuple[int, int, int] | None:
    for blob in reversed(_JSON_OBJ.findall(text)):
        try:
            d = json.loads(blob)
        except ValueError:
            continue
        if isinstance(d, dict):
            d = {str(k).lower(): v for k, v in d.items()}
            col = d.get("col", d.get("column"))
            if all(isinstance(v, int) and not isinstance(v, bool) for v in (d.get("image"), d.get("row"), col)):
                return d["image"], d["row"], col
    return None


def parse_answer(text: str, n_images: int, height: int, width: int) -> Answer:
    if not isinstance(text, str) or not text.strip():
        raise AnswerError("unparsable", "empty answer")
    found = _from_json(text)
    if found is None:
        tuples = _TUPLE.findall(text)
        if not tuples:
            raise AnswerError("unparsable", f"no (image, row, col) tuple in the answer {text[:200]!r}")
        found = tuple(int(v) for v in tuples[-1])
    image, row, col = found
    if not 0 <= image < n_images:
        raise AnswerError("bad_image", f"image index {image} is not one of 0..{n_images - 1}")
    if not (0 <= row < height and 0 <= col < width):
        raise AnswerError("out_of_range", f"pixel (row {row}, col {col}) is outside the {height}x{width} image")
    return Answer(image, row, col)
