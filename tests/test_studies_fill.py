"""The questionnaire driver's keyboard moves, on a small page in a real
Chromium: a Likert item rated by Space and ArrowRight, a ranking put in
order by its "Move up" buttons. (Filling the study's own page is tested
in test_studies_questionnaire.py and test_studies_serve.py.)"""

import pytest
from study_browser import LaunchOrSkip

import incapability.diagrams.studies.fill as mut

PAGE = """<!doctype html><html><body>
<fieldset id="likert">
  <input type="radio" name="l" value="1"><input type="radio" name="l" value="2">
  <input type="radio" name="l" value="3"><input type="radio" name="l" value="4">
  <input type="radio" name="l" value="5">
</fieldset>
<ol id="rank">
  <li data-item="0"><button class="up">up</button></li>
  <li data-item="1"><button class="up">up</button></li>
  <li data-item="2"><button class="up">up</button></li>
  <li data-item="3"><button class="up">up</button></li>
</ol>
<script>
for (const b of document.querySelectorAll("button.up")) {
  b.addEventListener("click", () => {
    const li = b.parentElement;
    if (li.previousElementSibling) {
      li.parentElement.insertBefore(li, li.previousElementSibling);
    }
    b.focus();
  });
}
</script></body></html>"""


@pytest.fixture(scope="module")
def page():
    with LaunchOrSkip() as browser:
        context = browser.new_context()
        page = context.new_page()
        page.set_content(PAGE)
        yield page
        context.close()


@pytest.mark.parametrize("value", [1, 3, 5])
def test_a_likert_item_is_rated_with_space_then_arrows(page, value):
    mut._Rate(page.locator("#likert"), value, page)
    checked = page.evaluate(
        "document.querySelector('#likert input:checked').value"
    )
    assert checked == str(value)


@pytest.mark.parametrize("target", [[2, 0, 3, 1], [3, 2, 1, 0], [0, 1, 2, 3]])
def test_a_ranking_is_put_in_the_target_order(page, target):
    group = page.locator("#rank")
    mut._Rank(group, target, page)
    order = group.locator("li").evaluate_all(
        "els => els.map(e => Number(e.dataset.item))"
    )
    assert order == target
