"""The protocol every ctrlfric result keeps, as python-control's results do.

A result (:class:`~ctrlfric.DesignResult`, :class:`~ctrlfric.RefinedDesign`,
:class:`~ctrlfric.QuantizedInput`, :class:`~ctrlfric.SwitchingMap`,
:class:`~ctrlfric.PulseComparison`, :class:`~ctrlfric.RobustTradeoff`) has a
fixed set of documented attributes and

* ``success`` and ``message``: whether it is what was asked for, and why not;
* ``summary()``: readable lines (also ``str(result)``);
* ``to_dict()``: JSON-ready fields with a ``'units'`` map (the command line
  prints it);
* ``plot(...)``: its figure as a :class:`control.ControlPlot`;
* ``_repr_html_()``: the summary as a table in a notebook;
* ``to_csv()`` / ``to_pandas()`` where it is a table
  (:class:`~ctrlfric.io.export.Tabular`).
"""

import numpy as np

from .export import Tabular, html_table

__all__ = ["Result", "FieldsResult", "StudyResult"]


def _text(value):
    """A summary cell as text: floats to 6 significant figures, arrays as lists."""
    if isinstance(value, float | np.floating):
        return f"{float(value):.6g}"
    if isinstance(value, np.ndarray | list | tuple):
        return ", ".join(_text(v) for v in value)
    return str(value)


class Result(Tabular):
    """Base of every ctrlfric result (see the module notes).

    Subclasses set ``success`` and ``message``, and define
    :meth:`summary_rows`, :meth:`to_dict` and :meth:`plot`.

    Examples
    --------
    >>> class Answer(Result):
    ...     title = "an answer"
    ...     def __init__(self):
    ...         self.success, self.message = True, "found"
    ...     def summary_rows(self):
    ...         return [("value", 42.0)]
    >>> print(Answer().summary())
    an answer: found
      value: 42
    """

    #: what the summary and the notebook table are headed with
    title = "ctrlfric result"
    success = True
    message = ""

    def summary_rows(self):
        """``(label, value)`` pairs of the summary (after the status)."""
        raise NotImplementedError

    def summary(self):
        """Readable multi-line summary: the status, then :meth:`summary_rows`."""
        lines = [f"{self.title}: {self.message}"]
        lines += [f"  {label}: {_text(value)}" for label, value in self.summary_rows()]
        return "\n".join(lines)

    def to_dict(self):
        """JSON-ready fields with a ``'units'`` map."""
        raise NotImplementedError

    def plot(self, **kwargs):
        """The result's figure (a :class:`control.ControlPlot`)."""
        raise NotImplementedError

    def _repr_html_(self):
        rows = [["status", self.message]] + [[label, _text(value)] for label, value in
                                             self.summary_rows()]
        return html_table(["", "value"], rows, caption=self.title)

    def __str__(self):
        return self.summary()


class StudyResult(Result):
    """A result of many designs (``designs``): it succeeds where every one of them passed
    its verification.

    Examples
    --------
    >>> from types import SimpleNamespace as Design
    >>> class Study(StudyResult):
    ...     designs = [Design(success=True), Design(success=False)]
    >>> Study().success, Study().message
    (False, '1 of 2 designs failed their verification')
    """

    @property
    def success(self):
        return all(d.success for d in self.designs)

    @property
    def message(self):
        failed = sum(not d.success for d in self.designs)
        if failed:
            return f"{failed} of {len(self.designs)} designs failed their verification"
        return f"all {len(self.designs)} designs verified"

    #: in a notebook: the study's table
    _repr_html_ = Tabular._repr_html_


class FieldsResult(Result):
    """A :class:`Result` built from exactly the attributes named in ``FIELDS`` (keyword
    arguments; a missing or unknown one is a ``TypeError`` naming both lists).

    Examples
    --------
    >>> class Pair(FieldsResult):
    ...     FIELDS = ("success", "message")
    >>> Pair(success=True, message="ok").message
    'ok'
    """

    FIELDS = ()

    def __init__(self, **fields):
        missing = set(self.FIELDS) - set(fields)
        unknown = set(fields) - set(self.FIELDS)
        if missing or unknown:
            raise TypeError(f"{type(self).__name__} needs exactly {self.FIELDS}; missing "
                            f"{sorted(missing)}, unknown {sorted(unknown)}")
        for name in self.FIELDS:
            setattr(self, name, fields[name])
