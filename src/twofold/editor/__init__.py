"""The twofold editor's server (`twofold edit`): a local HTTP and WebSocket API over one model file.

The browser page calls this API; the API calls the library. See ``docs/editor-api.md``.

- `create_app` makes the Starlette app for a model file and a session token.
- `run_editor` serves it on a free local port and opens the browser, as Jupyter does.
- `EditorSession` is the open document: revisions, edit operations, undo and redo, autosave, backup.

The server's dependencies (starlette, uvicorn) are imported only when `create_app` or `run_editor` is
first used, so ``import twofold.editor`` works without them.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from twofold.editor.app import create_app
    from twofold.editor.server import run_editor
    from twofold.editor.session import EditorSession

__all__ = ["EditorSession", "create_app", "run_editor"]


def __getattr__(name: str) -> Any:
    if name == "create_app":
        from twofold.editor.app import create_app

        return create_app
    if name == "run_editor":
        from twofold.editor.server import run_editor

        return run_editor
    if name == "EditorSession":
        from twofold.editor.session import EditorSession

        return EditorSession
    raise AttributeError(f"module 'twofold.editor' has no attribute {name!r}")
