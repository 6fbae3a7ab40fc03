"""Every public name of the package has a docstring, and the stubs declare the compiled names."""

import inspect
import os
import unittest

import mdplab
import mdplab.mdptoolbox as mdptoolbox


def public_members(obj):
    for name, member in inspect.getmembers(obj):
        # Methods and properties (data attributes carry their value's class docstring).
        if not name.startswith("_") and (callable(member) or isinstance(member, property)):
            yield name, member


class Docstrings(unittest.TestCase):
    def test_every_public_name(self):
        missing = []
        modules = [(mdplab, mdplab.__all__), (mdplab.problems, ["make", "grid", "list", "names",
                                                                "spec"]),
                   (mdptoolbox.mdp, mdptoolbox.mdp.__all__),
                   (mdptoolbox.example, ["forest", "rand", "small"])]
        for module, names in modules:
            for name in names:
                obj = getattr(module, name)
                if not inspect.getdoc(obj):
                    missing.append(f"{module.__name__}.{name}")
                if inspect.isclass(obj) and not issubclass(obj, BaseException):
                    for member_name, member in public_members(obj):
                        if inspect.getdoc(member) in (None, ""):
                            missing.append(f"{module.__name__}.{name}.{member_name}")
        self.assertEqual(missing, [])

    def test_stubs_declare_the_compiled_names(self):
        stub = os.path.join(os.path.dirname(mdplab.__file__), "_core.pyi")
        with open(stub, encoding="utf-8") as f:
            text = f.read()
        for name in dir(mdplab._core):
            if not name.startswith("_") or name == "_MdpEnv":
                self.assertIn(name, text, name)
        for name in dir(mdplab.Mdp):
            if not name.startswith("_"):
                self.assertIn(f"def {name}", text, f"Mdp.{name}")


if __name__ == "__main__":
    unittest.main()
