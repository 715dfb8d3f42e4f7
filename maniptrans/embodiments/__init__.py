"""Robot hands as plugins: a YAML in ``conf/embodiment`` plus URDFs in ``embodiments/<name>``."""

from maniptrans.embodiments.embodiment import Embodiment, EmbodimentError, Hand, load_embodiment_yaml
from maniptrans.embodiments.registry import list_embodiments, load_embodiment

__all__ = [
    "Embodiment",
    "EmbodimentError",
    "Hand",
    "list_embodiments",
    "load_embodiment",
    "load_embodiment_yaml",
]
