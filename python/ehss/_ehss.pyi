"""Type stub of the compiled module _ehss (python/src/Module.cpp, Study.cpp); use the ehss package."""
from typing import Any, Dict, List, Optional, Tuple

class RunSamples:
    """The samples of a finished run; arrays are built on request."""
    def supplies(self) -> List[str]: ...
    def ticks(self) -> int: ...
    @staticmethod
    def signal_names() -> List[str]: ...
    def signal(self, supply: str, name: str) -> Any:
        """One lane's signal as a new numpy.ndarray of float64, one value per tick."""
        ...

def parameters() -> List[Dict[str, Any]]:
    """Metadata of every parameter (key, default, unit, min, max, description, integer, choices)."""
    ...
def experiments() -> List[str]:
    """Ids of the built-in experiments."""
    ...
def signals() -> List[Dict[str, Any]]:
    """The signal catalogue: name, unit, description, scope, recorded."""
    ...
def run(experiment: str, sets: List[str], supplies: List[str], controller: str, profile: Optional[str],
        integrator: str, signals: bool = ...) -> Dict[str, Any]:
    """One simulated run: metrics, supplies (lane order), samples (RunSamples, or None with signals=False), units, columns, column_units, ok, error."""
    ...
def sweep(experiment: str, axes: List[Tuple[str, str]], samples: int, seed: Optional[int], jobs: int,
          sets: List[str], supplies: List[str], controller: str, profile: Optional[str], integrator: str,
          shard: Optional[Tuple[int, int]]) -> Dict[str, Any]:
    """A parameter study: the sweep document (points, pareto, missing, header keys)."""
    ...
def sweep_points(experiment: str, axes: List[Tuple[str, str]], samples: int, seed: Optional[int], jobs: int,
                 sets: List[str], supplies: List[str], controller: str, profile: Optional[str],
                 integrator: str) -> int:
    """The number of points of a study (inputs and every point checked, nothing run)."""
    ...
def replay(path: str) -> Dict[str, Any]:
    """Paper-style energies of a recording."""
    ...
def load_recording(path: str) -> Dict[str, Any]:
    """header, columns (name -> numpy.ndarray), units, complete."""
    ...
def merge(documents: List[str], names: List[str]) -> Dict[str, Any]:
    """Merges shard documents (JSON text) of one study, as ehss-cli merge --json; names label each in errors."""
    ...
def fit(recordings: List[str], fit: List[str], lanes: List[str], signals: str,
        weights: List[Tuple[str, float]], window_s: float, command_delay_ms: Optional[float], method: str,
        max_evals: int, jobs: int, params_file: Optional[str], sets: List[str], start: str,
        validate: List[str], integrator: str) -> Dict[str, Any]:
    """Rig calibration: document (the object of ehss-cli fit --json) and parameter_file (the fitted values)."""
    ...
