"""Type stub of the ehsctl module (python/ehsctl_module.cpp), for IDEs and type checkers.

Position control of electro-hydraulic actuators: the robust backstepping controller with an NN
saturation compensator, and the numerical study of its paper. SI units throughout.
"""
import os
from typing import Any, Callable, Iterator, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

PathLike = Union[str, os.PathLike]
# A scenario: an ehsctl.Scenario, a path to a TOML file, a dict of keys, or None (the paper's).
ScenarioLike = Union["Scenario", PathLike, Mapping[str, Any], None]
# Overrides: {"plant.mass_kg": 3.5}, {"plant": {"mass_kg": 3.5}} or ["plant.mass_kg=3.5"].
Overrides = Union[Mapping[str, Any], Sequence[str], None]
Array = npt.NDArray[np.float64]
# u = f(t, y, y_dot, p_L, (y_d, dy_d, ddy_d, dddy_d)), the spool command [m].
ControllerFunction = Callable[[float, float, float, float, Tuple[float, float, float, float]], float]
# progress(done, total), called every 0.1 s and at the end; or True for a tqdm bar.
Progress = Union[Callable[[int, int], Any], bool]

class ScenarioError(ValueError):
    """An invalid scenario: every problem, one per line, as `ehsctl check` prints them."""
    diagnostics: list[dict[str, str]]  # {location, key, text}

class Scenario:
    """A validated scenario, immutable: with_overrides() makes a new one. Pickles as its TOML."""
    @staticmethod
    def from_file(path: PathLike, overrides: Overrides = None) -> Scenario: ...
    @staticmethod
    def from_dict(values: Mapping[str, Any], overrides: Overrides = None) -> Scenario: ...
    @staticmethod
    def from_toml(text: str, source: str = "<string>", overrides: Overrides = None) -> Scenario: ...
    @staticmethod
    def paper(overrides: Overrides = None) -> Scenario: ...
    def with_overrides(self, overrides: Overrides) -> Scenario: ...
    def to_toml(self) -> str: ...
    def to_dict(self) -> dict[str, Any]: ...
    def keys(self) -> list[str]: ...
    def __getitem__(self, key: str) -> Any: ...
    def __contains__(self, key: str) -> bool: ...
    @property
    def name(self) -> str: ...
    @property
    def source(self) -> str: ...

class Result:
    """One run: the columns of timeseries.csv as numpy arrays, summary.json's metrics, the status.
    A mapping of its columns (len, keys, in, [name]); pickles with its arrays."""
    scenario: Scenario
    controller: str
    metrics: dict[str, Any]
    status: str  # "ok", "diverged" or "fault"
    t_end_s: float
    steps: int
    wall_time_s: float
    @property
    def columns(self) -> Tuple[str, ...]: ...
    t: Array
    y: Array
    y_d: Array
    e: Array
    u: Array
    u_sat: Array
    p_L: Array
    p_Ld: Array
    z: Array
    r: Array
    w_hat: Array
    y_dot: Array
    sigma: Array
    delta_hat: Array
    theta_z0: Array
    def __getitem__(self, column: str) -> Array: ...
    def __len__(self) -> int: ...
    def __contains__(self, column: str) -> bool: ...
    def __iter__(self) -> Iterator[str]: ...
    def keys(self) -> Any: ...
    def to_dict(self) -> dict[str, Array]: ...
    def to_pandas(self) -> Any:  # pandas.DataFrame
        ...

class Reproduction:
    """The paper's study as reproduce() wrote it."""
    out_dir: str
    cases: dict[str, dict[str, Any]]
    status: str
    table_markdown: str
    figures: list[str]
    figure_error: str

def run(scenario: ScenarioLike = None, overrides: Overrides = None, controller: Optional[ControllerFunction] = None,
        reference: Optional[Tuple[npt.ArrayLike, npt.ArrayLike]] = None,
        load: Optional[Tuple[npt.ArrayLike, npt.ArrayLike]] = None, out_dir: Optional[PathLike] = None) -> Result: ...
def reproduce(out_dir: PathLike = "results/paper", scenario: ScenarioLike = None, overrides: Overrides = None,
              figures: bool = True, threads: int = 2) -> Reproduction: ...
def montecarlo(scenario: ScenarioLike = None, overrides: Overrides = None, runs: int = 100, threads: int = 0,
               seed: int = 1, out_dir: PathLike = "results/montecarlo", figures: bool = True,
               progress: Optional[Progress] = None) -> dict[str, Any]: ...
def compare(scenario: ScenarioLike = None, overrides: Overrides = None,
            controllers: Optional[Sequence[str]] = None) -> dict[str, Result]: ...
def sweep(scenario: ScenarioLike = None, overrides: Overrides = None,
          vary: Mapping[str, Union[str, Sequence[Any]]] = ..., cases: str = "scenario", threads: int = 0,
          progress: Optional[Progress] = None) -> dict[str, Union[Array, list[str]]]: ...
def tune(scenario: ScenarioLike = None, overrides: Overrides = None,
         gains: Optional[Mapping[str, Tuple[float, float]]] = None, objective: str = "rms_error_m",
         constraints: Sequence[str] = (), loop_at: str = "", robust: int = 0, algorithm: str = "crs2+bobyqa",
         max_evals: int = 400,
         starts: int = 2, threads: int = 0, seed: int = 1, out_dir: Optional[PathLike] = None,
         progress: Optional[Progress] = None) -> dict[str, Any]: ...
def benchmark(tasks: Union[ScenarioLike, Sequence[ScenarioLike]] = None, overrides: Overrides = None,
              laws: Optional[Sequence[str]] = None, max_evals: int = 120, robust: int = 4, held_out: int = 16,
              threads: int = 0, seed: int = 1, out_dir: PathLike = "results/benchmark", resume: bool = False,
              figures: bool = False, progress: Optional[Progress] = None) -> dict[str, Any]: ...
def linearize(scenario: ScenarioLike = None, overrides: Overrides = None, at: str = "y=0.028,v=0",
              f_min_hz: float = 0.01, f_max_hz: float = 1e6, per_decade: int = 20,
              out_dir: Optional[PathLike] = None, figures: bool = True) -> dict[str, Any]: ...
def frf(scenario: ScenarioLike = None, overrides: Overrides = None, segments: int = 8, window: str = "hann",
        at_frequency_hz: float = 0.0, skip_s: float = 0.0, min_coherence: float = 0.99,
        out_dir: Optional[PathLike] = None, figures: bool = True) -> dict[str, Any]: ...
def bounds(scenario: ScenarioLike = None, overrides: Overrides = None, w_bar: float = 10.0, eps_bar: float = 1.0,
           k_n: float = 1e-5, kappa_z: Union[float, str] = 5e-5, printed_w_tilde: bool = False,
           run: bool = True) -> dict[str, Any]: ...
def identify(log: Union[PathLike, Mapping[str, npt.ArrayLike]], scenario: ScenarioLike = None,
             overrides: Overrides = None, estimate: str = ..., columns: str = "", input_hold: str = "zoh",
             derivatives: str = "automatic", segment_s: float = 1.0, max_substep_s: float = 0.0,
             max_iterations: int = 100, threads: int = 2, out_dir: Optional[PathLike] = None, figures: bool = True,
             progress: Optional[Progress] = None,
             validate: Union[None, PathLike, Mapping[str, npt.ArrayLike]] = None) -> dict[str, Any]: ...
def fmu(scenario: ScenarioLike = None, overrides: Overrides = None, out_dir: Optional[PathLike] = None,
        model: str = "all", binaries: Optional[PathLike] = None) -> dict[str, dict[str, Any]]: ...
def controllers() -> dict[str, str]: ...
def scenario_keys() -> list[dict[str, Any]]: ...
