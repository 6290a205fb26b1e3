# Type stubs of the extension module locodyn._native (Rust, PyO3). The documented API is the
# package locodyn (python/locodyn/__init__.py), which wraps these.
from os import PathLike
from typing import Callable, List, Optional, Union

__version__: str

class CaseError(ValueError):
    """A case key, argument or input file is not allowed."""

    key: Optional[str]
    """Dotted key path or argument named by the error."""
    value: Optional[str]
    """The value as written."""
    allowed: Optional[str]
    """What is allowed, with the unit."""
    unit: Optional[str]
    """The key's unit."""

class NumericalError(RuntimeError):
    """A run stopped by a numerical failure."""

    time_s: float
    """Simulated time of the failure, s."""
    what: str
    """What was detected, naming the component."""
    advice: str
    """What to change."""

class Case:
    @staticmethod
    def preset(name: str) -> Case: ...
    @staticmethod
    def from_toml(text: str, base_dir: Optional[Union[str, PathLike]] = None) -> Case: ...
    def set_many(self, items: List[str]) -> None: ...
    def get(self, key: str) -> str: ...
    def to_toml(self, commented: bool = True) -> str: ...
    @property
    def name(self) -> str: ...
    @property
    def base_dir(self) -> str: ...
    def deprecations(self) -> List[str]: ...
    @staticmethod
    def keys_json() -> str: ...

class RunResult:
    def summary_json(self) -> str: ...
    def channels_json(self) -> str: ...
    def statistics_json(self) -> str: ...
    def time_bytes(self) -> bytes: ...
    def channel_bytes(self, name: str) -> bytes: ...
    def spectrum_json(self, name: str) -> str: ...
    def lives_json(self) -> str: ...
    def write(self, dir: Union[str, PathLike], formats: Optional[List[str]] = None) -> str: ...

def run(
    case: Case,
    progress: Optional[Callable[[float], object]] = None,
    threads: Optional[int] = None,
) -> RunResult: ...
def study(
    spec: str,
    set: List[str] = ...,
    jobs: Optional[int] = None,
    out: Optional[str] = None,
    resume: bool = False,
) -> str: ...
def monotonic_s() -> float: ...
