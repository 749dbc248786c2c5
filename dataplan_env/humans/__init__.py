"""Scripted human models behind a small protocol (see :mod:`dataplan_env.humans.base`)."""

from dataplan_env.humans.base import HUMAN_MODELS, human_class, make_human
from dataplan_env.policy import Policy

__all__ = ["HUMAN_MODELS", "Policy", "human_class", "make_human"]
