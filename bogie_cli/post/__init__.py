"""Post-processors: comfort, safety and wear metrics as pure functions of arrays.

``comfort_metrics``, ``safety_metrics`` and ``wear_metrics`` return ``dict[str, Metric]``; the
study metric names are ``comfort.<name>``, ``safety.<name>`` and ``wear.<name>``.
"""

from bogie_cli.post.comfort import comfort_class, comfort_metrics
from bogie_cli.post.common import Metric, RecordTooShort
from bogie_cli.post.safety import safety_metrics
from bogie_cli.post.wear import wear_metrics

__all__ = ["Metric", "RecordTooShort", "comfort_class", "comfort_metrics", "safety_metrics",
           "wear_metrics"]
