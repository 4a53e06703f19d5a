"""The two-bubble stage (workflow/rules/two_bubbles.smk): a fixed sample of (start, target) configurations and the
controllers played on it."""
