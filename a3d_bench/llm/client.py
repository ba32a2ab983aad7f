"""A client for any OpenAI-compatible chat-completions endpoint with images (the `openai` package).

Configuration, first found wins: the environment (A3D_LLM_BASE_URL, A3D_LLM_MODEL, A3D_LLM_API_KEY;
OPENAI_API_KEY is read when A3D_LLM_API_KEY is unset), then a JSON file outside the repository
(A3D_LLM_CONFIG, default ~/.config/a3d-bench/llm.json, keys base_url, model, api_key). The key is
used for requests only: `describe()` (what results and logs record) never includes it.

Every request is retried with exponential backoff on timeouts, connection errors, rate limits and
5xx answers; a per-run budget caps the requests sent; answers are cached on disk keyed by the
sha256 of the request (model, messages, sampling settings), so a resumed run does not pay twice.
Failures raise `LLMRequestError` with a short reason (`timeout`, `http_error`, `budget`), which the
method turns into a failed attempt, never a crash.
"""
from __future__ import annotations

import hashlib
import json
import os
import time
from dataclasses import dataclass
from pathlib import Path

from ..atomic import write_text
from ..errors import ConfigError

ENV_VARS = ("A3D_LLM_BASE_URL", "A3D_LLM_MODEL", "A3D_LLM_API_KEY")
DEFAULT_CONFIG = Path.home() / ".config" / "a3d-bench" / "llm.json"
DEFAULT_CACHE = Path.home() / ".cache" / "a3d-bench" / "llm"


class LLMConfigError(ConfigError):
    """No endpoint configured (or a broken config file): raised before the first episode."""


class LLMRequestError(RuntimeError):
    def __init__(self, reason: str, message: str):
        super().__init__(message)
        self.reason = reason


@dataclass(frozen=True)
class Endpoint:
    base_url: str
    model: str
    api_key: str

    @classmethod
    def from_environment(cls) -> "Endpoint":
        path = Path(os.environ.get("A3D_LLM_CONFIG", DEFAULT_CONFIG)).expanduser()
        file: dict = {}
        if path.is_file():
            try:
                file = json.loads(path.read_text())
            except ValueError as e:
                raise LLMConfigError(f"{path} is not valid JSON ({e}); it needs base_url, model, api_key") from None
        base_url = os.environ.get("A3D_LLM_BASE_URL") or file.get("base_url")
        model = os.environ.get("A3D_LLM_MODEL") or file.get("model")
        key = os.environ.get("A3D_LLM_API_KEY") or os.environ.get("OPENAI_API_KEY") or file.get("api_key")
        missing = [n for n, v in zip(ENV_VARS, (base_url, model, key)) if not v]
        if missing:
            raise LLMConfigError(
                f"the llm method needs an OpenAI-compatible endpoint: set {', '.join(missing)} (e.g. "
                f"A3D_LLM_BASE_URL=https://api.openai.com/v1 A3D_LLM_MODEL=gpt-4o A3D_LLM_API_KEY=...), or write "
                f"base_url, model and api_key into {path} (outside the repository)")
        return cls(str(base_url), str(model), str(key))


class ChatClient:
    def __init__(self, endpoint: Endpoint, timeout: float = 60.0, retries: int = 3, backoff: float = 1.0,
                 budget: int = 1000, cache_dir: Path | str | None = DEFAULT_CACHE, temperature: float = 0.0,
                 max_tokens: int = 64):
        try:
            import openai
        except ImportError:
            raise LLMConfigError("the llm method needs the openai package: pip install openai") from None
        self._openai = openai
        self.endpoint = endpoint
        self.timeout, self.retries, self.backoff, self.budget = timeout, retries, backoff, budget
        self.temperature, self.max_tokens = temperature, max_tokens
        self.cache_dir = Path(cache_dir).expanduser() if cache_dir else None
        self.sent = 0
        self._client = openai.OpenAI(base_url=endpoint.base_url, api_key=endpoint.api_key, timeout=timeout,
                                     max_retries=0)  # retries are ours: counted against the budget

    def describe(self) -> dict:
        """What a result records about the client: never the key."""
        return {"base_url": self.endpoint.base_url, "model": self.endpoint.model, "timeout": self.timeout,
                "retries": self.retries, "budget": self.budget, "temperature": self.temperature}

    def _key(self, messages: list) -> str:
        blob = json.dumps({"model": self.endpoint.model, "messages": messages, "temperature": self.temperature,
                           "max_tokens": self.max_tokens}, sort_keys=True)
        return hashlib.sha256(blob.encode()).hexdigest()

    def complete(self, messages: list) -> tuple[str, bool]:
        """The answer text for `messages` and whether it came from the cache."""
        key = self._key(messages)
        cached = self.cache_dir / f"{key}.json" if self.cache_dir else None
        if cached is not None and cached.is_file():
            return json.loads(cached.read_text())["answer"], True
        err: Exception | None = None
        for attempt in range(self.retries + 1):
            if self.sent >= self.budget:
                raise LLMRequestError("budget", f"the run's request budget ({self.budget}) is spent")
            self.sent += 1
            try:
                r = self._client.chat.completions.create(model=self.endpoint.model, messages=messages,
                                                         temperature=self.temperature, max_tokens=self.max_tokens)
                text = r.choices[0].message.content or ""
                break
            except self._openai.APITimeoutError:
                err = LLMRequestError("timeout", f"no answer within {self.timeout} s")
            except self._openai.APIStatusError as e:
                err = LLMRequestError("http_error", f"HTTP {e.status_code}: {str(e)[:200]}")
                if e.status_code < 500 and e.status_code != 429:
                    raise err from None  # a client error does not get better by retrying
            except self._openai.APIConnectionError as e:
                err = LLMRequestError("http_error", f"cannot reach {self.endpoint.base_url}: {e}")
            if attempt < self.retries:
                time.sleep(self.backoff * 2 ** attempt)
        else:
            raise err
        if cached is not None:
            write_text(cached, json.dumps({"answer": text, "model": self.endpoint.model}))
        return text, False
