# scripts/ - deps.sh (the Debian packages the project needs) and
# check_deps.py: the layout's dependency rules (DEVELOPING.md) checked on
# every #include line, the first step of `make test` (it takes a second).

.PHONY: test-deps
test-deps:
	@scripts/check_deps.py --self-test && scripts/check_deps.py

TEST_STEPS += test-deps
