from typing import Literal

AnalysisResultStopped = Literal['converged', 'max_cycles', 'max_evaluations', 'max_seconds', 'weight_bound']

ANALYSIS_RESULT_STOPPED_VALUES: set[AnalysisResultStopped] = { 'converged', 'max_cycles', 'max_evaluations', 'max_seconds', 'weight_bound',  }

def check_analysis_result_stopped(value: str) -> AnalysisResultStopped:
    if value in ANALYSIS_RESULT_STOPPED_VALUES:
        return value
    raise TypeError(f"Unexpected value {value!r}. Expected one of {ANALYSIS_RESULT_STOPPED_VALUES!r}")
