"""The language: Autolev text -> statement objects.

Takes a script's text (``grammar/autolev.lark`` read by lark's LALR parser); gives a list
of ``statements`` dataclasses, each with the ``Location`` of its first token, or an
``AlrunError`` on the script's line (``diagnostics``: open brackets, misspelt or not yet
supported words).  It knows no physics: it never imports ``alrun.mechanics``.
"""
