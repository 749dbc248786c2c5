"""Scripted human models behind a small protocol (see :mod:`dataplan_env.humans.base`)."""

from dataplan_env.humans.base import HUMAN_MODELS, HumanModel, human_class, make_human

__all__ = ["HUMAN_MODELS", "HumanModel", "human_class", "make_human"]
