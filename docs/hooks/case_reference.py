"""mkdocs hook: fills the case-file reference page with the tables of the case file's JSON Schema,
made from the slosh that is installed, when the site is built, so that the page cannot go stale."""

from mkdocs.exceptions import PluginError
from slosh.case import Case
from slosh.case.reference import reference_markdown

PAGE = "case-reference.md"
PLACEHOLDER = "<!-- case schema -->"


def on_page_markdown(markdown, page, **kwargs):
    if page.file.src_uri != PAGE:
        return markdown
    if PLACEHOLDER not in markdown:
        raise PluginError(f"docs/{PAGE} has lost the line {PLACEHOLDER}, where the case schema's tables go")
    return markdown.replace(PLACEHOLDER, reference_markdown(Case.model_json_schema()))
