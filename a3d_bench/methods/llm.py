"""`llm`: the LLM-guided baseline of the paper (its appendix, "Prompt Design").

Per attempt: the four RGB views (front, back, left, right; llm/views.py, 640x360 by default) and
the paper's prompt for the task (llm/prompt.py) go to an OpenAI-compatible chat endpoint
(llm/client.py: configured by A3D_LLM_BASE_URL / A3D_LLM_MODEL / A3D_LLM_API_KEY); the answer
(image, row, col) is parsed (llm/parse.py), the pixel mapped through that view's world position
map to the 3-D point it shows and snapped to the nearest point of the base's observed cloud within
`snap_tolerance`; the direction is that point's surface normal (the convention of the tasks: the
gripper comes from where the normal points). Every failure is a failed attempt with its reason,
never a crash: `unparsable`, `bad_image`, `out_of_range` (the answer), `off_object` (the pixel
shows no base surface), `timeout`, `http_error`, `budget` (the request). Like the paper's, the
method has no interaction context: each attempt asks afresh (cached answers are reused only for
an identical request).

It needs the env only to render its cameras at the views' resolution (`needs_env`); it reads no
privileged state (hidden parameters, the operation's direction).
"""
from __future__ import annotations

import base64
import io

import numpy as np

from ..llm.client import ChatClient, Endpoint, LLMRequestError
from ..llm.parse import AnswerError, parse_answer
from ..llm.prompt import VIEW_ORDER, build_prompt
from ..llm.views import ViewCameras, pixel_to_point
from ..tasks.support import InvalidAction
from ..provenance import BehaviourChange
from .base import Decision, SupportMethod, protocol_action
from .registry import register_method


def _png_data_url(rgb: np.ndarray) -> str:
    from PIL import Image

    buf = io.BytesIO()
    Image.fromarray(rgb).save(buf, format="PNG")
    return "data:image/png;base64," + base64.b64encode(buf.getvalue()).decode()


@register_method("llm")
class LLMGuidedSupport(SupportMethod):
    role = "LLM-guided"
    name = "llm"
    needs_env = True  # renders its own views; never reads the env's privileged state
    transport_reasons = frozenset({"timeout", "http_error"})
    arg_ranges = {"width": (64, 1920), "height": (64, 1080), "timeout": (0.1, None), "retries": (0, 10),
                  "budget": (1, None), "snap_tolerance": (0.0, None)}
    behaviour_changes = (BehaviourChange("the pick-up fingers open across the wall (protocol_action)", ("pickup",)),)

    def __init__(self, seed: int = 0, width: int = 640, height: int = 360, timeout: float = 60.0, retries: int = 3,
                 budget: int = 1000, snap_tolerance: float = 0.02, cache: str | None = None):
        self.seed = seed
        self.width, self.height = int(width), int(height)
        self.timeout, self.retries, self.budget = float(timeout), int(retries), int(budget)
        self.snap_tolerance = float(snap_tolerance)
        self.cache = cache
        self.client: ChatClient | None = None
        self.cameras = ViewCameras(self.width, self.height)
        self.last_record: dict = {}

    def bind(self, task: str) -> None:
        """Fails before the first episode (LLMConfigError naming the variables) without an endpoint."""
        kwargs = {"cache_dir": self.cache} if self.cache is not None else {}
        self.client = ChatClient(Endpoint.from_environment(), timeout=self.timeout, retries=self.retries,
                                 budget=self.budget, **kwargs)

    def transport_target(self) -> str:
        return self.client.endpoint.base_url if self.client is not None else ""

    def messages(self, task: str, furniture_type: str, views) -> list:
        content = [{"type": "text", "text": build_prompt(task, furniture_type)}]
        content += [{"type": "image_url", "image_url": {"url": _png_data_url(v.rgb)}} for v in views]
        return [{"role": "user", "content": content}]

    def act(self, obs, context, env=None) -> Decision:
        if env is None:
            raise ValueError("the llm method needs the env to render its camera views")
        if self.client is None:
            self.bind(obs.task)
        views = self.cameras.render(env)
        self.last_record = {"images": {v.name: v.rgb for v in views}, "answer": None, "pixel": None, "reason": ""}
        try:
            text, cached = self.client.complete(self.messages(obs.task, env.active.spec.furniture_type, views))
        except LLMRequestError as e:
            return self._fail(e.reason, str(e))
        self.last_record.update(answer=text, cached=cached)
        try:
            a = parse_answer(text, len(views), self.height, self.width)
        except AnswerError as e:
            return self._fail(e.reason, str(e))
        view = views[a.image]
        self.last_record["pixel"] = (a.image, a.row, a.col)
        i, dist = pixel_to_point(view, a.row, a.col, obs.base_points, self.snap_tolerance)
        if i is None:
            where = "no surface" if not np.isfinite(dist) else f"a surface {dist * 100:.1f} cm from the base part"
            return self._fail("off_object", f"pixel (row {a.row}, col {a.col}) of the {view.name} view shows {where}")
        p = obs.base_points[i]
        return Decision(protocol_action(obs, p[:3], p[3:6]), candidates=p[None, :3].astype(np.float64),
                        record=dict(self.last_record))

    def _fail(self, reason: str, message: str) -> Decision:
        self.last_record["reason"] = reason
        return Decision(InvalidAction(reason, message), record=dict(self.last_record))

    def config(self) -> dict:
        c = {"seed": self.seed, "width": self.width, "height": self.height, "snap_tolerance": self.snap_tolerance,
             "views": list(VIEW_ORDER)}
        if self.client is not None:
            c["client"] = self.client.describe()  # never the key
        return c
