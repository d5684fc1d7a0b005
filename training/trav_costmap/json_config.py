"""JSON round trip of the networks' config dataclasses (CostNetConfig, FastScnnConfig): the config
travels as JSON in a weights file's ``__metadata__["config"]``; unknown keys are refused and the
result is validated."""
from __future__ import annotations

import dataclasses
import json
from typing import Any, Dict, Type, TypeVar

T = TypeVar("T", bound="JsonConfig")


class JsonConfig:
    """Base of a @dataclass config with a validate() method."""

    def validate(self) -> None:  # overridden
        pass

    def to_dict(self) -> Dict[str, Any]:
        return dataclasses.asdict(self)  # type: ignore[call-overload]

    def to_json(self) -> str:
        return json.dumps(self.to_dict(), sort_keys=True)

    @classmethod
    def from_dict(cls: Type[T], d: Dict[str, Any]) -> T:
        known = {f.name for f in dataclasses.fields(cls)}  # type: ignore[arg-type]
        unknown = set(d) - known
        if unknown:
            raise ValueError(f"unknown config keys: {sorted(unknown)}")
        cfg = cls(**d)
        cfg.validate()
        return cfg
