# pickcube: the two commands of the README, and the pieces they are made of.
#
#   make demo   build the library and run the demo
#   make test   run every test: lints; Rust (unit, property, doc); C conformance (C99/C11/
#               C++17, shared and static, ASan+UBSan, valgrind) and install/consumer tests;
#               the C/C++ examples, scripted under Xvfb with screenshots checked; the C++,
#               C# (Mono), Unity and Unreal binding tests
#
# Both install the Debian packages they need first (scripts/setup-debian.sh).

CARGO ?= cargo

.PHONY: all build demo test setup test-rust test-c test-examples test-bindings lint doc install clean

all: build

setup:
	bash scripts/setup-debian.sh

build:
	$(CARGO) build --release

demo: setup build
	bash scripts/demo.sh

test: setup lint test-rust test-c test-examples test-bindings
	@echo "make test: all suites passed"

test-rust:
	$(CARGO) test --workspace

test-c:
	bash scripts/test-c.sh

# C++ / C# (Mono) / Unity (stubs) / Unreal conversion tests of the bindings.
test-bindings:
	bash scripts/test-bindings.sh

# The examples against the installed package, scripted under Xvfb (reuses test-c's build).
test-examples:
	bash scripts/test-examples.sh

lint:
	$(CARGO) fmt --all -- --check
	$(CARGO) clippy --workspace --all-targets -- -D warnings
	RUSTDOCFLAGS="-D warnings" $(CARGO) doc --no-deps -p pickcube

doc:
	$(CARGO) doc --no-deps -p pickcube

install:
	bash scripts/install.sh $(or $(PREFIX),/usr/local)

clean:
	$(CARGO) clean
