"""The iCub URDF prepared for PyBullet: made once into the cache, never into site-packages."""

import subprocess
import sys
import xml.etree.ElementTree as ET

from sim import assets


def test_the_prepared_urdf_goes_to_the_cache_and_is_reused(tmp_path, monkeypatch):
    monkeypatch.setenv(assets.CACHE_VARIABLE, str(tmp_path))
    first = assets.prepared_icub_urdf()
    assert first.parent == tmp_path / "icub"
    stamp = first.stat().st_mtime_ns
    assert assets.prepared_icub_urdf() == first
    assert first.stat().st_mtime_ns == stamp


def test_the_preparation_is_deterministic_and_complete(tmp_path):
    source, package_root = assets.icub_source()
    text = source.read_text()
    prepared = assets.prepare_urdf(text, package_root)
    assert prepared == assets.prepare_urdf(text, package_root)
    root = ET.fromstring(prepared)
    links = root.findall("link")
    assert len(links) > 128  # why PyBullet must merge fixed links
    assert all(link.find("inertial") is not None for link in links)
    assert "package://" not in prepared
    assert root.find("gazebo") is None


def test_the_cache_key_follows_the_preparation_version(tmp_path, monkeypatch):
    monkeypatch.setenv(assets.CACHE_VARIABLE, str(tmp_path))
    current = assets.prepared_icub_urdf()
    monkeypatch.setattr(assets, "PREPARATION_VERSION", assets.PREPARATION_VERSION + 1)
    assert assets.prepared_icub_urdf() != current


def test_importing_sim_does_not_import_pybullet():
    code = "import sys, sim; print('pybullet' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"
