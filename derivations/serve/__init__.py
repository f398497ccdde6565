"""The practice page: ``derivations serve`` runs ``app.create_app`` under uvicorn (``pip install -e ".[serve]"``)."""
